// BatchComparison: the RMPC and the baseline paired over a seeded batch of random scenarios
// (rmpc compare --batch): one entry per seed with both runs' summaries, every RMPC solve time of
// the batch pooled, and the table and CSV made from them.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

struct BatchEntry {
  std::uint64_t seed = 0;
  RunSummary rmpc, ssm;
};

struct BatchComparison {
  std::string scenario;
  std::vector<BatchEntry> entries;
  std::vector<double> rmpc_solve_ms;  // every solve of every RMPC run (ms)
  double simulated_time = 0.0;        // (s) over both controllers' runs
  double wall_time = 0.0;             // (s)
  // The task's completion time with no objects, per controller (none: not done): the time lost
  // of a run is its completion time less this.
  std::optional<double> rmpc_no_objects, ssm_no_objects;

  void add(std::uint64_t seed, const RunResult& rmpc, const RunResult& ssm);
};

// The paired figures: tasks done (and why not: blocked, stopped, time ran out), completion time
// (median, mean) and the ratio rmpc/ssm per scenario (median, mean, worst), collisions and contacts
// with a standing arm and prediction misses (totals, and the scenarios with any), the time lost to
// the objects (median, worst) and the ratio of the RMPC's to the baseline's (median, worst; over
// the scenarios where the baseline lost at least sim::kLostRatioMinimum), the worst clearance,
// time stopped and in RMPC mode, solve times pooled (median, p99, max), fallbacks (and by cause),
// unavoidable contacts, stops (and by cause), the faults injected, measurements rejected, objects
// predicted and monitor interventions, the time blocked at a station (mean, and the blockages),
// the batch's real-time factor, and a line naming the reason for each run not done.
void print_batch_table(std::FILE* out, const BatchComparison& batch);

// One row per scenario: seed, then for rmpc and ssm: done, completion time, min clearance,
// collisions, struck while stopped, time stopped; and the ratio. Throws std::runtime_error naming
// the file when it cannot be written.
void write_batch_csv(const std::filesystem::path& path, const BatchComparison& batch);

}  // namespace rmpc::sim
