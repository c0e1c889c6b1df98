// The scenario's optional tables [faults], [guard], [solver], [prediction] and [monitor]
// (scenario.h), read with
// the same located, range-checked errors as the rest of the file. The [faults] reader is also a
// campaign family's `faults` table (rmpc::campaign), which takes exactly the same keys.
#pragma once

#include <cstddef>

#include "rmpc/config/toml_reader.h"
#include "rmpc/sim/fault_settings.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// Reads whichever of the five tables `top` holds into s (s.detection_radius already read).
void read_optional_tables(const config::toml_reader::Reader& r,
                          const config::toml_reader::Table& top, Scenario& s);

// The keys of one [faults] table `tb` (every sub-table optional) into a fresh FaultSettings.
FaultSettings read_fault_table(const config::toml_reader::Reader& r,
                               const config::toml_reader::Table& tb);

// The keys of one [monitor] table `tb`.
safety::MonitorSettings read_monitor_table(const config::toml_reader::Reader& r,
                                           const config::toml_reader::Table& tb);

// The object a dropout of the [faults] table `tb` names must be below `objects`, the number of
// objects every run has; `whose` says where they come from, for the message.
void check_fault_object(const config::toml_reader::Reader& r, const config::toml_reader::Table& tb,
                        const FaultSettings& f, std::size_t objects, std::string_view whose);

// speed_factor must not make `fastest` (m/s, the fastest object listed or drawn) faster than
// config::limits::kSpeed allows.
void check_fault_speed(const config::toml_reader::Reader& r, const config::toml_reader::Table& tb,
                       const FaultSettings& f, double fastest, std::string_view whose);

// The object a dropout names must be one of the scenario's, and its objects no faster than
// allowed at speed_factor (once its objects are known).
void check_fault_objects(const config::toml_reader::Reader& r,
                         const config::toml_reader::Table& top, const Scenario& s);

}  // namespace rmpc::sim
