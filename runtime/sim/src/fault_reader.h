// The scenario's optional tables [faults], [guard], [solver] and [monitor] (scenario.h), read with the same
// located, range-checked errors as the rest of the file.
#pragma once

#include "rmpc/config/toml_reader.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// Reads whichever of the four tables `top` holds into s (s.detection_radius already read).
void read_optional_tables(const config::toml_reader::Reader& r,
                          const config::toml_reader::Table& top, Scenario& s);

// The object a dropout names must be one of the scenario's (once its objects are known).
void check_fault_objects(const config::toml_reader::Reader& r,
                         const config::toml_reader::Table& top, const Scenario& s);

}  // namespace rmpc::sim
