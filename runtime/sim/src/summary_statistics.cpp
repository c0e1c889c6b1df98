#include "rmpc/sim/summary_statistics.h"

#include "rmpc/sim/sorted_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <fmt/format.h>

namespace rmpc::sim {

void count_events(std::span<const RunEvent> events, RunSummary& s) {
  s.faults_injected = s.measurements_rejected = s.predictions = s.monitor_interventions = 0;
  for (const RunEvent& e : events) {
    switch (e.kind) {
      case RunEventKind::kRejected:
        ++s.measurements_rejected;
        break;
      case RunEventKind::kPredicted:
        ++s.predictions;
        break;
      case RunEventKind::kIntervention:
        ++s.monitor_interventions;
        break;
      case RunEventKind::kStop:
      case RunEventKind::kFallback:
      case RunEventKind::kBlocked:
      case RunEventKind::kUnblocked:
        break;
      default:
        ++s.faults_injected;
    }
  }
}

void fill_outcome(RunResult& r) {
  RunSummary& s = r.summary;
  s.blocks = 0;
  s.time_blocked = 0.0;
  const RunEvent* open = nullptr;  // the blockage not yet lifted
  const RunEvent* last_stop = nullptr;
  for (const RunEvent& e : r.events) {
    if (e.kind == RunEventKind::kBlocked) {
      ++s.blocks;
      open = &e;
    } else if (e.kind == RunEventKind::kUnblocked && open) {
      s.time_blocked += e.t - open->t;
      open = nullptr;
    } else if (e.kind == RunEventKind::kStop) {
      last_stop = &e;
    }
  }
  if (open) s.time_blocked += r.t_final - open->t;
  if (s.task_done) {
    s.unfinished.clear();
    return;
  }
  if (!s.unfinished.empty()) return;  // read from a run file's first line
  if (open) {
    s.unfinished = fmt::format("blocked at the {} by object {} since {:.1f} s", open->cause,
                               open->object, open->t);
  } else if (!r.samples.empty() && r.samples.back().mode == control::Mode::kStopped) {
    // Since the stop the run ended in began; its cause as the controller gave it, or (a run read
    // back, whose rows do not hold it) as its stop event did.
    auto first = r.samples.rbegin();
    while (first + 1 != r.samples.rend() && (first + 1)->mode == control::Mode::kStopped) ++first;
    const control::StopCause cause = r.samples.back().stop_cause;
    const std::string_view name = cause != control::StopCause::kNone
                                      ? control::stop_cause_name(cause)
                                  : last_stop ? last_stop->cause
                                              : std::string_view("-");
    s.unfinished = fmt::format("protective stop ({}) since {:.1f} s", name, first->t);
  } else {
    s.unfinished = "time ran out";
  }
}

void fill_sample_statistics(RunResult& r, const Eigen::Vector3d& p4_final, double dt) {
  RunSummary& s = r.summary;
  s.samples = static_cast<int>(r.samples.size());
  std::vector<double> solve_ms, iterations;
  std::vector<Eigen::Vector3d> p4;
  solve_ms.reserve(r.samples.size());
  p4.reserve(r.samples.size() + 1);
  int stopped = 0, rmpc = 0;
  s.fallbacks = s.fallbacks_failed = s.fallbacks_over_time = s.fallbacks_over_iterations = 0;
  s.stops = s.stops_at_base = s.stops_critical = s.stops_object_lost = s.stops_never_valid = 0;
  s.fallbacks_injected = 0;
  s.iterations_total = 0;
  bool was_stopped = false;
  control::StopCause last_cause = control::StopCause::kNone;
  for (const Sample& k : r.samples) {
    const bool is_stopped = k.mode == control::Mode::kStopped;
    stopped += is_stopped ? 1 : 0;
    s.stops += is_stopped && !was_stopped ? 1 : 0;
    // By cause: as a stop begins, and as its cause changes (a stop for an object near, then
    // for one lost).
    if (is_stopped && (!was_stopped || k.stop_cause != last_cause)) {
      s.stops_at_base += k.stop_cause == control::StopCause::kObjectAtBase ? 1 : 0;
      s.stops_critical += k.stop_cause == control::StopCause::kCriticalRegion ? 1 : 0;
      s.stops_object_lost += k.stop_cause == control::StopCause::kObjectLost ? 1 : 0;
      s.stops_never_valid += k.stop_cause == control::StopCause::kNeverValid ? 1 : 0;
    }
    was_stopped = is_stopped;
    last_cause = k.stop_cause;
    s.fallbacks_injected += k.cause == control::FallbackCause::kInjected ||
                                    k.cause == control::FallbackCause::kInjectedSlow
                                ? 1
                                : 0;
    s.fallbacks_failed += k.cause == control::FallbackCause::kSolveFailed ? 1 : 0;
    s.fallbacks_over_time += k.cause == control::FallbackCause::kOverTime ? 1 : 0;
    s.fallbacks_over_iterations += k.cause == control::FallbackCause::kOverIterations ? 1 : 0;
    rmpc += (k.mode == control::Mode::kRmpc || k.mode == control::Mode::kRejoin) ? 1 : 0;
    s.fallbacks += k.fallback ? 1 : 0;
    if (k.solved) {
      solve_ms.push_back(k.solve_ms);
      iterations.push_back(k.iterations);
      s.iterations_total += k.iterations;
    }
    p4.push_back(k.p4);
  }
  p4.push_back(p4_final);
  s.time_stopped = stopped * dt;
  s.time_rmpc = rmpc * dt;

  s.solves = static_cast<int>(solve_ms.size());
  s.solve_ms_median = median(solve_ms);
  s.solve_ms_p99 = nearest_rank(solve_ms, 0.99);
  s.solve_ms_max = solve_ms.empty() ? 0.0 : solve_ms.back();   // sorted by the two above
  s.iterations_median = static_cast<int>(median(iterations));  // a half for an even count
  s.iterations_p99 = static_cast<int>(nearest_rank(iterations, 0.99));
  s.iterations_max = iterations.empty() ? 0 : static_cast<int>(iterations.back());
  count_events(r.events, s);
  fill_outcome(r);
  s.rms_jerk = rms_jerk(p4, dt);
  s.vertical_reversals = vertical_reversals(p4, dt);
}

}  // namespace rmpc::sim
