// run_scenario: one closed-loop run of a scenario with a named controller ("rmpc" or "ssm"), as
// the commands share it. The RMPC's solver package (whole-arm-rmpc) is generated for the
// scenario's arm, compiled and cached on first use (rmpc::builder).
#pragma once

#include <cstdio>
#include <optional>
#include <string_view>

#include "rmpc/builder/package_builder.h"
#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::cli {

// The package builder's options for the commands: a build says so on stderr, once per package
// and process, and where it is cached (the first use of an arm and horizon takes seconds).
builder::PackageBuildOptions announced_build_options();

// Throws std::invalid_argument for an unknown controller name.
sim::RunResult run_scenario(std::string_view controller, const sim::Scenario& scenario);

// The completion time of the scenario's task with its objects removed (sim::without_objects)
// under the controller, or nothing when that run does not finish the task.
std::optional<double> no_object_time(std::string_view controller, const sim::Scenario& scenario);

// Prints the run's completion time with no objects and the time it lost to them.
void print_time_lost(std::FILE* out, const sim::RunSummary& run, std::optional<double> no_objects);

// Prints both controllers' times with no objects, the times they lost and the ratio of the
// RMPC's to the baseline's (sim::lost_ratio).
void print_time_lost_pair(std::FILE* out, const sim::RunSummary& rmpc,
                          std::optional<double> rmpc_no_objects, const sim::RunSummary& ssm,
                          std::optional<double> ssm_no_objects);

// Prints the task's nominal trajectory's duration, its largest rates and rate changes against
// the arm's bounds and its jerk, then whether it stays inside the robust invariant set Z
// (control::RobustInvariantSet) for the scenario's worst object that the arm can lift over
// (taller ones it retracts from), and where it first leaves Z if it does.
void print_invariant_set_check(std::FILE* out, const sim::Scenario& scenario);

}  // namespace rmpc::cli
