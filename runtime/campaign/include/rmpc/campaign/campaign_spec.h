// CampaignSpec: a Monte-Carlo campaign read from a TOML file (examples/campaigns/*.toml): a base
// scenario (the arm, the task, the detection circle, the sensor, the baseline and the
// simulation), the seeds and controllers, and the families of situations (sim::ObjectFamily,
// with optional sensor settings and faults). Every run is a pure function of (family, seed,
// controller) and the base scenario's files. Errors name the file, line and key
// (config::ConfigError).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/model/interval.h"
#include "rmpc/safety/monitor_settings.h"
#include "rmpc/sim/object_family.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::campaign {

struct Family {
  std::string name;  // letters, digits, '-' and '_'
  sim::ObjectFamily objects;
  std::optional<model::Interval> sensor_delay;  // (s) replaces the base's delay range
  std::optional<double> sensor_error_scale;     // replaces the base's error scale
  // The family's `faults` table, the keys of a scenario's [faults]: replaces the base's [faults]
  // in each of its runs (the base's [guard] and [solver] stay).
  std::optional<sim::FaultSettings> faults;
  // The family's `monitor` table: replaces the spec's [monitor] in its "+monitor" runs (e.g. the
  // lag of the family's plant).
  std::optional<safety::MonitorSettings> monitor;
};

struct CampaignSpec {
  std::string name;
  std::string text;                 // the spec file, as read (stored with the results)
  std::filesystem::path base_file;  // resolved against the spec file's folder
  std::string base_text;            // the base scenario file, as read
  sim::Scenario base;               // its listed and [random] objects are not used
  std::uint64_t first_seed = 1;
  int seeds = 1;  // seeds first_seed, first_seed + 1, ...
  // "rmpc", "ssm", and "rmpc+monitor", "ssm+monitor": the same with the spec's safety monitor.
  std::vector<std::string> controllers;
  std::optional<safety::MonitorSettings> monitor;  // the spec's [monitor] table
  std::vector<Family> families;
  // The fastest object speed the base scenario is written for (its [random] speed range and
  // its listed objects): runs with a faster object are flagged.
  double assumed_max_speed = 0.0;
};

CampaignSpec load_campaign_spec(const std::filesystem::path& path);
CampaignSpec parse_campaign_spec(std::string_view toml_text, std::string_view source_name,
                                 const std::filesystem::path& base_dir);

// The reference runs' family: the base task with no objects, run once per controller (at the
// first seed), against which the time each run loses to its objects is measured. Its name
// cannot be a family's (names hold only letters, digits, '-' and '_').
inline constexpr const char* kReferenceFamily = "(no objects)";
const Family& reference_family();

// The scenario of one run: the base with the family's objects drawn from the seed and the
// sensor's errors (and faults) from it too, and the family's sensor settings and faults.
sim::Scenario run_scenario(const CampaignSpec& spec, const Family& family, std::uint64_t seed);
// The same for one of the spec's controllers: with the spec's [monitor] for a "+monitor" one.
sim::Scenario run_scenario(const CampaignSpec& spec, const Family& family, std::uint64_t seed,
                           std::string_view controller);

// A campaign controller's name less "+monitor": the controller that runs ("rmpc" or "ssm").
inline constexpr std::string_view kMonitorSuffix = "+monitor";
std::string_view base_controller(std::string_view controller);

}  // namespace rmpc::campaign
