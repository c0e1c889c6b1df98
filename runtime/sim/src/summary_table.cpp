#include "rmpc/sim/summary_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "rmpc/control/command.h"

namespace rmpc::sim {
namespace {

constexpr std::size_t kRows = 34;

struct Row {
  const char* figure;
  std::string value;
};

std::string seconds(double v) {
  return std::isnan(v) ? std::string("not done") : fmt::format("{:.2f} s", v);
}

// "0", or "3 (2 solve failed, 1 over iteration budget)".
std::string fallbacks(const RunSummary& s) {
  if (s.fallbacks == 0) return "0";
  std::string causes;
  const std::pair<int, control::FallbackCause> counts[] = {
      {s.fallbacks_failed, control::FallbackCause::kSolveFailed},
      {s.fallbacks_over_time, control::FallbackCause::kOverTime},
      {s.fallbacks_over_iterations, control::FallbackCause::kOverIterations},
      {s.fallbacks_injected, control::FallbackCause::kInjected}};
  for (const auto& [n, cause] : counts)
    if (n > 0)
      causes += fmt::format("{}{} {}", causes.empty() ? "" : ", ", n,
                            control::fallback_cause_name(cause));
  // A run read back from its CSV knows its fallbacks but not their causes.
  return causes.empty() ? fmt::format("{}", s.fallbacks)
                        : fmt::format("{} ({})", s.fallbacks, causes);
}

// "0", or "2 (1 object at base, 1 object lost)".
std::string stops(const RunSummary& s) {
  std::string causes;
  const std::pair<int, control::StopCause> counts[] = {
      {s.stops_at_base, control::StopCause::kObjectAtBase},
      {s.stops_critical, control::StopCause::kCriticalRegion},
      {s.stops_object_lost, control::StopCause::kObjectLost},
      {s.stops_never_valid, control::StopCause::kNeverValid}};
  for (const auto& [n, cause] : counts)
    if (n > 0)
      causes +=
          fmt::format("{}{} {}", causes.empty() ? "" : ", ", n, control::stop_cause_name(cause));
  return causes.empty() ? fmt::format("{}", s.stops) : fmt::format("{} ({})", s.stops, causes);
}

std::array<Row, kRows> rows(const RunSummary& s) {
  const std::string clearance = std::isinf(s.min_clearance)
                                    ? std::string("no object")
                                    : fmt::format("{:.3f} m", s.min_clearance);
  return {{
      {"task done", s.task_done ? "yes" : "no"},
      {"unfinished", s.task_done ? std::string("-") : s.unfinished},
      {"completion time", seconds(s.task_done ? s.completion_time : NAN)},
      {"cycles done", fmt::format("{}", s.cycles_done)},
      {"simulated time", seconds(s.simulated_time)},
      {"samples", fmt::format("{}", s.samples)},
      {"min whole-arm clearance", clearance},
      {"collisions (arm moving)", fmt::format("{}", s.collisions)},
      {"struck while stopped", fmt::format("{}", s.struck_while_stopped)},
      {"unavoidable contacts", fmt::format("{}", s.unavoidable_contacts)},
      {"prediction misses",
       fmt::format("{} of {} predicted discs", s.prediction_misses, s.predictions_checked)},
      {"time stopped", seconds(s.time_stopped)},
      {"stops", stops(s)},
      {"time blocked",
       fmt::format("{:.2f} s ({} blockage{})", s.time_blocked, s.blocks, s.blocks == 1 ? "" : "s")},
      {"faults injected", fmt::format("{}", s.faults_injected)},
      {"measurements rejected", fmt::format("{}", s.measurements_rejected)},
      {"objects predicted", fmt::format("{} object-samples", s.predictions)},
      {"monitor interventions", fmt::format("{}", s.monitor_interventions)},
      {"time in RMPC mode", seconds(s.time_rmpc)},
      {"solves", fmt::format("{}", s.solves)},
      {"solve iterations median", fmt::format("{}", s.iterations_median)},
      {"solve iterations p99", fmt::format("{}", s.iterations_p99)},
      {"solve iterations max", fmt::format("{}", s.iterations_max)},
      {"solve wall time median", fmt::format("{:.3f} ms", s.solve_ms_median)},
      {"solve wall time p99", fmt::format("{:.3f} ms", s.solve_ms_p99)},
      {"solve wall time max", fmt::format("{:.3f} ms", s.solve_ms_max)},
      {"fallbacks", fallbacks(s)},
      {"joint-bound violations", fmt::format("{}", s.joint_bound_violations)},
      {"least height over floor",
       fmt::format("{:.3f} m (P3, P4; {} sampled state{} below)", s.min_floor_height,
                   s.floor_violations, s.floor_violations == 1 ? "" : "s")},
      {"rate-bound violations", fmt::format("{}", s.rate_bound_violations)},
      {"RMS jerk of P4", fmt::format("{:.3f} m/s^3", s.rms_jerk)},
      {"P4 vertical reversals", fmt::format("{}", s.vertical_reversals)},
      {"wall time", fmt::format("{:.3f} s", s.wall_time)},
      {"real-time factor", fmt::format("{:.1f}x", s.real_time_factor)},
  }};
}

std::size_t figure_width(const std::array<Row, kRows>& r) {
  std::size_t w = 0;
  for (const Row& row : r) w = std::max(w, std::string_view(row.figure).size());
  return w;
}

}  // namespace

void print_summary(std::FILE* out, const RunSummary& s, std::string_view name) {
  const auto r = rows(s);
  const std::size_t w = figure_width(r);
  fmt::print(out, "{:<{}}  {}\n", "", w, name);
  for (const Row& row : r) fmt::print(out, "{:<{}}  {}\n", row.figure, w, row.value);
}

void print_summary_pair(std::FILE* out, const RunSummary& a, std::string_view name_a,
                        const RunSummary& b, std::string_view name_b) {
  const auto ra = rows(a), rb = rows(b);
  const std::size_t w = figure_width(ra);
  std::size_t wa = name_a.size();
  for (const Row& row : ra) wa = std::max(wa, row.value.size());
  std::size_t wb = name_b.size();
  for (const Row& row : rb) wb = std::max(wb, row.value.size());
  fmt::print(out, "{:<{}}  {:>{}}  {:>{}}\n", "", w, name_a, wa, name_b, wb);
  for (std::size_t i = 0; i < kRows; ++i)
    fmt::print(out, "{:<{}}  {:>{}}  {:>{}}\n", ra[i].figure, w, ra[i].value, wa, rb[i].value, wb);
}

}  // namespace rmpc::sim
