// The seeded generator of a scenario's [random] objects (see RandomObjects in scenario.h).
#pragma once

#include <vector>

#include "rmpc/sim/cylinder.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// Appends `spec.count` objects with ids first_id, first_id + 1, ...: each starts on the detection
// circle at a time drawn in the start range and walks a straight line passing the base at a
// distance drawn in the miss range, at a speed, height and radius drawn in theirs; it leaves when
// it crosses the detection circle again. An object whose path comes within
// spec.station_clearance of a station is drawn again (std::invalid_argument when the
// ranges leave no such path).
void draw_objects(const RandomObjects& spec, double detection_radius, int first_id,
                  std::vector<Cylinder>& out);

}  // namespace rmpc::sim
