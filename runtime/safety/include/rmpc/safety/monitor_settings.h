// MonitorSettings: what the safety monitor (safety_monitor.h) assumes of the objects and of the
// arm's actuators: the scenario's [monitor] table.
#pragma once

namespace rmpc::safety {

struct MonitorSettings {
  // The fastest an object may move, in any direction (m/s); 1.6 m/s is the walking speed of
  // ISO 13855. An object's reachable set grows at this speed from its last valid measurement,
  // whatever velocity was measured.
  double object_speed = 1.6;
  // The time constant of the first-order lag the monitor assumes between the commanded and the
  // actual joint rates (s); 0 for an arm that follows its command exactly.
  double lag = 0.0;
  // Added to every object's radius and height (m): the height's measurement error and what the
  // lag model leaves out.
  double margin = 0.1;
  // A measured position up to this far outside the reachable set of the last valid one is
  // measurement noise, not an impossible jump (m).
  double position_tolerance = 0.1;
};

}  // namespace rmpc::safety
