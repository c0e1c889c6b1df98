#include "rmpc/campaign/run_record.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace rmpc::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
using R = RunRecord;

const std::array<RunColumn, 48> kColumns = {{
    {"objects", &R::objects},
    {"fastest", &R::fastest},
    {"beyond_assumed_speed", &R::beyond_assumed_speed},
    {"done", &R::done},
    {"completion_time", &R::completion_time, false, kNaN},
    {"cycles_done", &R::cycles_done},
    {"simulated_time", &R::simulated_time},
    {"samples", &R::samples},
    {"min_clearance", &R::min_clearance, false, kInf},
    {"collisions", &R::collisions},
    {"struck_while_stopped", &R::struck_while_stopped},
    {"time_stopped", &R::time_stopped},
    {"stops", &R::stops},
    {"time_rmpc", &R::time_rmpc},
    {"solves", &R::solves},
    {"iterations_total", &R::iterations_total},
    {"iterations_median", &R::iterations_median},
    {"iterations_p99", &R::iterations_p99},
    {"iterations_max", &R::iterations_max},
    {"fallbacks", &R::fallbacks},
    {"fallbacks_failed", &R::fallbacks_failed},
    {"fallbacks_over_time", &R::fallbacks_over_time},
    {"fallbacks_over_iterations", &R::fallbacks_over_iterations},
    {"joint_bound_violations", &R::joint_bound_violations},
    {"rate_bound_violations", &R::rate_bound_violations},
    {"min_floor_height", &R::min_floor_height},
    {"floor_violations", &R::floor_violations},
    {"rms_jerk", &R::rms_jerk},
    {"vertical_reversals", &R::vertical_reversals},
    {"unavoidable_contacts", &R::unavoidable_contacts},
    {"stops_at_base", &R::stops_at_base},
    {"stops_critical", &R::stops_critical},
    {"stops_object_lost", &R::stops_object_lost},
    {"stops_never_valid", &R::stops_never_valid},
    {"fallbacks_injected", &R::fallbacks_injected},
    {"faults_injected", &R::faults_injected},
    {"measurements_rejected", &R::measurements_rejected},
    {"predictions", &R::predictions},
    {"prediction_misses", &R::prediction_misses},
    {"monitor_interventions", &R::monitor_interventions},
    {"blocks", &R::blocks},
    {"time_blocked", &R::time_blocked},
    {"ended_blocked", &R::ended_blocked},
    {"ended_stopped", &R::ended_stopped},
    {"solve_ms_median", &R::solve_ms_median, true},
    {"solve_ms_p99", &R::solve_ms_p99, true},
    {"solve_ms_max", &R::solve_ms_max, true},
    {"wall_time", &R::wall_time, true},
}};

// Fixed-size values in the host's byte order: both ends are the same program.
template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
T take(std::string_view& in) {
  if (in.size() < sizeof(T)) throw std::invalid_argument("decode_record: the record is cut short");
  T v;
  std::memcpy(&v, in.data(), sizeof v);
  in.remove_prefix(sizeof v);
  return v;
}

void put_text(std::string& out, const std::string& s) {
  put(out, static_cast<std::uint64_t>(s.size()));
  out += s;
}

std::string take_text(std::string_view& in) {
  const auto n = take<std::uint64_t>(in);
  if (n > in.size()) throw std::invalid_argument("decode_record: the record is cut short");
  std::string s(in.substr(0, n));
  in.remove_prefix(n);
  return s;
}

}  // namespace

std::span<const RunColumn> run_columns() {
  return kColumns;
}

std::string encode_record(const RunRecord& r) {
  std::string out;
  put_text(out, r.family);
  put(out, r.seed);
  put_text(out, r.controller);
  for (const RunColumn& c : kColumns) {
    if (const auto* l = std::get_if<long RunRecord::*>(&c.field))
      put(out, static_cast<std::int64_t>(r.**l));
    else
      put(out, r.*std::get<double RunRecord::*>(c.field));
  }
  return out;
}

RunRecord decode_record(std::string_view in) {
  RunRecord r;
  r.family = take_text(in);
  r.seed = take<std::int64_t>(in);
  r.controller = take_text(in);
  for (const RunColumn& c : kColumns) {
    if (const auto* l = std::get_if<long RunRecord::*>(&c.field))
      r.** l = static_cast<long>(take<std::int64_t>(in));
    else
      r.*std::get<double RunRecord::*>(c.field) = take<double>(in);
  }
  if (!in.empty()) throw std::invalid_argument("decode_record: bytes after the record");
  return r;
}

RunRecord make_record(std::string family, std::int64_t seed, const sim::RunResult& run,
                      const sim::Scenario& sc, double assumed_max_speed) {
  RunRecord r;
  r.family = std::move(family);
  r.seed = seed;
  r.controller = run.controller;
  r.objects = static_cast<long>(sc.objects.size());
  for (const sim::Cylinder& c : sim::moving_objects(sc))
    r.fastest = std::max(r.fastest, c.speed_bound());
  r.beyond_assumed_speed = r.fastest > assumed_max_speed ? 1 : 0;
  const sim::RunSummary& s = run.summary;
  r.done = s.task_done ? 1 : 0;
  r.completion_time = s.task_done ? s.completion_time : kNaN;
  r.cycles_done = s.cycles_done;
  r.simulated_time = s.simulated_time;
  r.samples = s.samples;
  r.min_clearance = s.min_clearance;
  r.collisions = s.collisions;
  r.struck_while_stopped = s.struck_while_stopped;
  r.time_stopped = s.time_stopped;
  r.stops = s.stops;
  r.time_rmpc = s.time_rmpc;
  r.solves = s.solves;
  r.iterations_total = s.iterations_total;
  r.iterations_median = s.iterations_median;
  r.iterations_p99 = s.iterations_p99;
  r.iterations_max = s.iterations_max;
  r.fallbacks = s.fallbacks;
  r.fallbacks_failed = s.fallbacks_failed;
  r.fallbacks_over_time = s.fallbacks_over_time;
  r.fallbacks_over_iterations = s.fallbacks_over_iterations;
  r.joint_bound_violations = s.joint_bound_violations;
  r.rate_bound_violations = s.rate_bound_violations;
  r.min_floor_height = s.min_floor_height;
  r.floor_violations = s.floor_violations;
  r.rms_jerk = s.rms_jerk;
  r.vertical_reversals = s.vertical_reversals;
  r.unavoidable_contacts = s.unavoidable_contacts;
  r.stops_at_base = s.stops_at_base;
  r.stops_critical = s.stops_critical;
  r.stops_object_lost = s.stops_object_lost;
  r.stops_never_valid = s.stops_never_valid;
  r.fallbacks_injected = s.fallbacks_injected;
  r.faults_injected = s.faults_injected;
  r.measurements_rejected = s.measurements_rejected;
  r.predictions = s.predictions;
  r.prediction_misses = s.prediction_misses;
  r.monitor_interventions = s.monitor_interventions;
  r.blocks = s.blocks;
  r.time_blocked = s.time_blocked;
  r.ended_blocked = s.outcome() == sim::RunSummary::Outcome::kBlocked ? 1 : 0;
  r.ended_stopped = s.outcome() == sim::RunSummary::Outcome::kStopped ? 1 : 0;
  r.solve_ms_median = s.solve_ms_median;
  r.solve_ms_p99 = s.solve_ms_p99;
  r.solve_ms_max = s.solve_ms_max;
  r.wall_time = s.wall_time;
  return r;
}

}  // namespace rmpc::campaign
