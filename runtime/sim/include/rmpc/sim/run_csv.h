// The time series of a RunResult as CSV. The first line says what the run was made from,
//   # rmpc run: controller=rmpc; scenario=paper; arm=default-arm; arm_fingerprint=<16 hex>;
//     dt=0.1; link_radius=0.1; seed=7; done=1; cycles=3; min_clearance=0.5251; collisions=0;
//     struck_while_stopped=0            (one line; seed: of the drawn objects; then the outcome:
//     the summary's task_done, cycles_done, min_clearance (over the sub-steps) and contacts)
// then a header, then one row per sample,
//   t, alpha, beta, gamma, theta, u_alpha, u_beta, u_gamma, u_theta, mode, fallback, solve_ms,
//   iterations, p4x, p4y, p4z, clearance, then obj<i>_x, obj<i>_y, obj<i>_h, obj<i>_present
// for each object i of the scenario (i = its id). mode is its name (nominal, rmpc, rejoin,
// slowed, stopped), fallback and obj<i>_present are 0 or 1, clearance is inf when no object is
// present; numbers are written in the shortest form that reads back exactly.
//
// The RMPC's plans go to a second file (write_plan_csv): t, step, p4x, p4y, p4z, one row per
// planned step (1..N) of every sample that had a plan.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// The header line (without the newline) for `object_count` objects.
std::string run_csv_header(std::size_t object_count);

// Writes the CSV to an open stream, or to a file (created or replaced); throws
// std::runtime_error naming the file when it cannot be written. Names in the first line have
// ';' and line breaks replaced by '_'.
void write_run_csv(std::FILE* out, const RunResult& r);
void write_run_csv(const std::filesystem::path& path, const RunResult& r);
void write_plan_csv(const std::filesystem::path& path, const RunResult& r);
// Where the plans of a run written to `run_csv` go: run.csv -> run.plan.csv.
std::filesystem::path plan_csv_path(const std::filesystem::path& run_csv);

// Reads a run back: the first line's fields (the outcome into the summary, with its completion and
// simulated times), samples and objects (not the rest of the summary, the collisions or plans).
// Throws std::runtime_error naming the file, the line and the column on anything else: a missing or
// truncated file, a missing first line or column, a value that is not a number, an unknown mode.
RunResult read_run_csv(const std::filesystem::path& path);

// The named columns of a CSV file with a header line, one vector of numbers ("inf" too) per name,
// in the file's order of rows (blank lines skipped; none when it has no rows). Throws
// std::runtime_error naming the file (and line): missing or empty (`what` says what it should
// be), a missing column, a row of another length, a value that is not a number.
std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& path,
                                                  const std::vector<std::string>& names,
                                                  std::string_view what);

// The scenario a run was made with: `scenario` itself, or with its drawn objects and sensor
// errors drawn again from the run's seed (a run of rmpc simulate --seed S).
Scenario scenario_of_run(const Scenario& scenario, const RunResult& run);
// Throws std::invalid_argument saying what differs between a run and the scenario it is to be
// read with: the scenario's name, the arm (by fingerprint), the sample time, the links' radius,
// the number of objects, the seed of drawn objects; or that the run has no samples.
void check_run_matches(const Scenario& scenario, const RunResult& run);

// Reads the plans of a run read back by read_run_csv into r.plans; columns are found by name
// (t, p4x, p4y, p4z; others are ignored). Throws std::runtime_error naming the file and line on
// a missing file or column, a value that is not a number, or a t that is not one of r's samples
// or goes back in time.
void read_plan_csv(const std::filesystem::path& path, RunResult& r);

}  // namespace rmpc::sim
