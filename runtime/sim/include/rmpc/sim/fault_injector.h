// FaultInjector: the sensor faults and joint noise of a scenario's [faults], applied to each
// measurement the SensorModel makes before the controller sees it. Its draws come from a stream of
// its own (derived from the sensor's seed), a fixed number per object and sample whatever is
// seen, so the SensorModel's draws, and a run without faults, stay as they are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rmpc/control/measurement.h"
#include "rmpc/sim/fault_settings.h"
#include "rmpc/sim/random_stream.h"
#include "rmpc/sim/run_event.h"

namespace rmpc::sim {

class FaultInjector {
 public:
  // objects: the scenario's number of objects (ids 0 .. objects - 1); dt: the sample time (s).
  FaultInjector(const FaultSettings& faults, std::uint64_t sensor_seed, std::size_t objects,
                double dt);

  // The extra delay of this sample's frame (s): LateFault::extra or 0. Call once per sample,
  // before the measurement; records a kLate event.
  double extra_delay(double t, std::vector<RunEvent>& events);
  // Dropouts, missed detections, frozen, invalid and outlying reports, position noise and joint
  // noise, applied to m in place; each injected fault recorded.
  void apply(control::Measurement& m, std::vector<RunEvent>& events);

 private:
  bool dropped(int id) const;

  FaultSettings faults_;
  double dt_;
  RandomStream rng_;
  int all_dropout_left_ = 0;                      // samples left of a dropout of all objects
  std::vector<int> dropout_left_;                 // per object
  std::vector<int> frozen_left_;                  // per object
  std::vector<control::ObjectMeasurement> last_;  // per object: the last report
  std::vector<char> has_last_;
  std::vector<double> draws_;  // this sample's, eight per object
  std::size_t next_time_ = 0;  // the next of faults.dropout.times (sorted)
};

}  // namespace rmpc::sim
