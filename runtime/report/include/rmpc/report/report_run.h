// ReportRun: one run as `rmpc report` reads it back: the time series written by rmpc simulate or
// compare (sim::read_run_csv), the RMPC's plans from <run>.plan.csv and its fault events from
// <run>.events.csv where those files exist, and the summary figures that the samples give,
// checked against the scenario the report is for.
#pragma once

#include <filesystem>
#include <vector>

#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::report {

struct ReportRun {
  std::filesystem::path file;
  std::filesystem::path plan_file;  // empty when the run has no plan file
  // Empty when the run has no events file (a run made here keeps its events in run.events).
  std::filesystem::path events_file;
  // With run.plans from the plan file, and run.summary as the simulator made it: the outcome
  // from the file's first line, the rest from the samples (sim::fill_sample_statistics); the
  // bound violations, wall_time and real_time_factor stay 0 (not in the CSV).
  sim::RunResult run;
  // The validator's continuous trajectory of this run (rmpc validate --dense-csv), where given:
  // its times, P4's height and the whole-arm clearance between the samples.
  std::filesystem::path dense_file;
  std::vector<double> dense_t, dense_p4z, dense_clearance;
};

// Throws std::runtime_error naming the file (and line, for a bad row) when a file is missing,
// truncated or malformed (the events file as sim::read_events_csv checks it), or when the run does
// not match the scenario (sim::check_run_matches, with the objects drawn again from the run's seed:
// sim::scenario_of_run).
ReportRun load_report_run(const std::filesystem::path& csv, const sim::Scenario& scenario);

// Adds the dense trajectory in `csv` (columns t, p4z and clearance, found by name) to the run.
// Throws std::runtime_error naming the file (and line) when it is missing, truncated or
// malformed (sim::read_csv_columns: every cell a finite number, clearance also inf), lacks a
// column, has times that do not increase, or runs outside the run's time span.
void load_dense_trajectory(const std::filesystem::path& csv, ReportRun& run);

}  // namespace rmpc::report
