// RunRecord: one run of a campaign, as stored (one row of the results' runs table): its key
// (family, seed, controller), what was drawn, and every figure `rmpc simulate` prints. The wall
// times are apart (RunColumn::wall): every other figure is the same on any machine and any
// number of workers.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::campaign {

struct RunRecord {
  std::string family;
  std::int64_t seed = 0;
  std::string controller;
  // What was drawn.
  long objects = 0;
  double fastest = 0.0;           // the fastest object as it moved (m/s, speed_factor included)
  long beyond_assumed_speed = 0;  // 1: faster than CampaignSpec::assumed_max_speed
  // The run.
  long done = 0;
  double completion_time = 0.0;  // (s) NaN when not done
  long cycles_done = 0;
  double simulated_time = 0.0;
  long samples = 0;
  double min_clearance = 0.0;  // (m) +inf when no object was present
  long collisions = 0;         // arm moving
  long struck_while_stopped = 0;
  double time_stopped = 0.0;
  long stops = 0;
  double time_rmpc = 0.0;
  long solves = 0;
  long iterations_total = 0, iterations_median = 0, iterations_p99 = 0, iterations_max = 0;
  long fallbacks = 0, fallbacks_failed = 0, fallbacks_over_time = 0, fallbacks_over_iterations = 0;
  long joint_bound_violations = 0, rate_bound_violations = 0;
  double min_floor_height = 0.0;  // (m) of P3 and P4 above the workspace floor
  long floor_violations = 0;      // sampled states below it
  double rms_jerk = 0.0;
  long vertical_reversals = 0;
  // Faults ([faults], [guard]): contacts no stop could avoid, stops and fallbacks by cause, and
  // the fault events counted.
  long unavoidable_contacts = 0;
  long stops_at_base = 0, stops_critical = 0, stops_object_lost = 0, stops_never_valid = 0;
  long fallbacks_injected = 0;
  long faults_injected = 0, measurements_rejected = 0, predictions = 0;
  long prediction_misses = 0;      // predicted discs the object was outside of (RunSummary)
  long monitor_interventions = 0;  // commands the safety monitor replaced by a stop
  // Blocked stations: the blockages, their time (s), and how a run not done ended (1: blocked at a
  // station, or in a protective stop; neither: its time ran out).
  long blocks = 0;
  double time_blocked = 0.0;
  long ended_blocked = 0, ended_stopped = 0;
  // Wall times: the machine's, not the run's.
  double solve_ms_median = 0.0, solve_ms_p99 = 0.0, solve_ms_max = 0.0;
  double wall_time = 0.0;  // (s) of the whole run
};

// A stored figure: its column name, its member, whether it is a wall time, and (for doubles)
// what a missing value (SQL NULL, written for NaN and infinities) stands for.
struct RunColumn {
  const char* name;
  std::variant<long RunRecord::*, double RunRecord::*> field;
  bool wall = false;
  double absent = 0.0;
};

// The figures after the key, in the table's order.
std::span<const RunColumn> run_columns();

// A record as bytes and back, exactly (doubles bit for bit), to send it between processes.
// decode_record throws std::invalid_argument on bytes that are not an encoded record.
std::string encode_record(const RunRecord& record);
RunRecord decode_record(std::string_view bytes);

// The record of a finished run; `assumed_max_speed` flags fast objects.
RunRecord make_record(std::string family, std::int64_t seed, const sim::RunResult& run,
                      const sim::Scenario& scenario, double assumed_max_speed);

}  // namespace rmpc::campaign
