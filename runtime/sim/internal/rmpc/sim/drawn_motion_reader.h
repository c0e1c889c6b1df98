// The keys of a drawn objects' motion table (DrawnMotion): [random.motion] in a scenario, a
// campaign family's `motion` (rmpc::campaign), with the same located, range-checked errors.
#pragma once

#include "rmpc/config/toml_reader.h"
#include "rmpc/sim/drawn_motion.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// The motion table `tb` for up to `count` drawn objects whose least speed is speed_min (m/s),
// in scenario s (its arm and detection radius read).
DrawnMotion read_drawn_motion_table(const config::toml_reader::Reader& r,
                                    const config::toml_reader::Table& tb, const Scenario& s,
                                    int count, double speed_min);

}  // namespace rmpc::sim
