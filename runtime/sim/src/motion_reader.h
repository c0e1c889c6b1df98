// An object's [objects.motion] table (the motion models of scenario.h), read with the same
// located, range-checked errors as the rest of the scenario file.
#pragma once

#include <cstdint>
#include <vector>

#include "rmpc/config/toml_reader.h"
#include "rmpc/sim/cylinder.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// The object (or, for a group, its members) whose position, radius, height, start and end are
// in `base`, moving as its motion table says; ids from base.id on. Paths run until the object's
// end, or the run's max_time when it has none. `segments` counts the paths' segments so far,
// across the scenario, against config::limits::kMaxPathSegments.
std::vector<Cylinder> read_motion(const config::toml_reader::Reader& r,
                                  const config::toml_reader::Table& object, const Cylinder& base,
                                  const Scenario& s, std::int64_t& segments);

// [random.motion] (DrawnMotion), with [random]'s other keys and the detection radius read.
DrawnMotion read_drawn_motion(const config::toml_reader::Reader& r,
                              const config::toml_reader::Table& random, const Scenario& s);

// The walker's path of `c` drawn for the scenario's seed (random.seed and the object's id).
void draw_walker(Cylinder& c, const Scenario& s);

}  // namespace rmpc::sim
