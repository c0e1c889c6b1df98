// The RMPC's plans of a run as CSV, beside its run.csv (run_csv.h): t, step, p4x, p4y, p4z, one
// row per planned step (1..N) of every sample that had a plan; numbers in the shortest form that
// reads back exactly. Read back as data a program wrote, so a corrupted or cut file is refused.
#pragma once

#include <filesystem>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

// Writes r's plans to a file (created or replaced); throws std::runtime_error naming the file
// when it cannot be written.
void write_plan_csv(const std::filesystem::path& path, const RunResult& r);
// Where the plans of a run written to `run_csv` go: run.csv -> run.plan.csv.
std::filesystem::path plan_csv_path(const std::filesystem::path& run_csv);

// Reads the plans of a run read back by read_run_csv into r.plans (header t,step,p4x,p4y,p4z).
// Throws std::runtime_error naming the file and line, as read_run_csv does, on a bad header, a
// cell that is not a finite number in its range (P4 kCoordinate), a t that is not one of r's
// samples or goes back in time, steps that do not count 1, 2, ... within a plan (at most
// config::limits::kMaxHorizon), plans of different lengths (a file cut in a plan).
void read_plan_csv(const std::filesystem::path& path, RunResult& r);

}  // namespace rmpc::sim
