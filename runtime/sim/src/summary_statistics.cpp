#include "rmpc/sim/summary_statistics.h"

#include "rmpc/sim/sorted_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace rmpc::sim {

void fill_sample_statistics(RunResult& r, const Eigen::Vector3d& p4_final, double dt) {
  RunSummary& s = r.summary;
  s.samples = static_cast<int>(r.samples.size());
  std::vector<double> solve_ms, iterations;
  std::vector<Eigen::Vector3d> p4;
  solve_ms.reserve(r.samples.size());
  p4.reserve(r.samples.size() + 1);
  int stopped = 0, rmpc = 0;
  s.fallbacks = s.fallbacks_failed = s.fallbacks_over_time = s.fallbacks_over_iterations = 0;
  s.stops = 0;
  s.iterations_total = 0;
  bool was_stopped = false;
  for (const Sample& k : r.samples) {
    const bool is_stopped = k.mode == control::Mode::kStopped;
    stopped += is_stopped ? 1 : 0;
    s.stops += is_stopped && !was_stopped ? 1 : 0;
    was_stopped = is_stopped;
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
  s.rms_jerk = rms_jerk(p4, dt);
  s.vertical_reversals = vertical_reversals(p4, dt);
}

}  // namespace rmpc::sim
