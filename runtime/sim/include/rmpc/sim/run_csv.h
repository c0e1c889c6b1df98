// The time series of a RunResult as CSV. The first line says what the run was made from,
//   # rmpc run: controller=rmpc; scenario=paper; arm=default-arm; arm_fingerprint=<16 hex>;
//     dt=0.1; link_radius=0.1; seed=7; samples=300; done=1; cycles=3; min_clearance=0.5251;
//     collisions=0; struck_while_stopped=0; unavoidable=0; prediction_misses=0;
//     predictions_checked=4200[; unfinished=blocked at the place by object 0 since 12.4 s]
// (one line; seed: the [random] seed of the drawn objects, optional when read; samples: the
// number of rows, so that a file cut at a row boundary is known; then the outcome: the summary's
// task_done, cycles_done, min_clearance (over the sub-steps), contacts, prediction counts and, for
// a run not done, why (RunSummary::unfinished; optional when read)), then a header, then
// one row per sample,
//   t, alpha, beta, gamma, theta, u_alpha, u_beta, u_gamma, u_theta, mode, fallback, solve_ms,
//   iterations, p4x, p4y, p4z, clearance, then obj<i>_x, obj<i>_y, obj<i>_h, obj<i>_present
// for each object i of the scenario (i = its id). mode is its name (nominal, rmpc, rejoin,
// slowed, stopped), fallback and obj<i>_present are 0 or 1, clearance is inf when no object is
// present; numbers are written in the shortest form that reads back exactly.
//
// The RMPC's plans go to a second file (plan_csv.h), the run's fault events to a third
// (run_events_csv.h), and run_matches.h checks a run against its scenario.
//
// It is read back as data a program wrote (every line ended, every cell what the writer can
// write, within config::limits), so a corrupted or cut file is refused, never read.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

// The header line (without the newline) for `object_count` objects.
std::string run_csv_header(std::size_t object_count);

// A name (controller, scenario, arm) as the first line holds it: ';' and control characters
// (line breaks among them) replaced by '_'.
std::string run_csv_name(std::string_view name);

// Writes the CSV to an open stream, or to a file (created or replaced); throws
// std::runtime_error naming the file when it cannot be written. Names in the first line are
// run_csv_name's.
void write_run_csv(std::FILE* out, const RunResult& r);
void write_run_csv(const std::filesystem::path& path, const RunResult& r);

// Reads a run back: the first line's fields (the outcome into the summary, with its completion and
// simulated times), samples and objects (not the rest of the summary, the collisions or plans),
// with r.file = path. Throws std::runtime_error naming the file, and the line, column or key and
// the text found, on anything the writer does not write: not a regular file or larger than
// config::limits::kMaxRunBytes; a first line with a missing, unknown or repeated key or a bad
// value (controller rmpc or ssm, dt within kSampleTime, link_radius within kLength, counts
// non-negative integers, done 0 or 1, unfinished only with done=0); a header of other columns; a
// row of another length, a cell that is not a finite number in its range (joints kAngle, rates
// kRate, P4 kCoordinate, clearance finite or inf, solve_ms >= 0, iterations a non-negative integer,
// flags 0 or 1, mode a mode's name); a time that is not k dt for row k (rows missing, repeated or
// out of order); other than `samples` rows, or a last line without its line end (a truncated file);
// an outcome the rows contradict (min_clearance is the least clearance, contacts exactly when it is
// <= 0).
RunResult read_run_csv(const std::filesystem::path& path);

}  // namespace rmpc::sim
