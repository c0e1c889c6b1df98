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
  std::vector<double> solve_ms;
  std::vector<Eigen::Vector3d> p4;
  solve_ms.reserve(r.samples.size());
  p4.reserve(r.samples.size() + 1);
  int stopped = 0, rmpc = 0;
  s.fallbacks = 0;
  for (const Sample& k : r.samples) {
    stopped += k.mode == control::Mode::kStopped ? 1 : 0;
    rmpc += (k.mode == control::Mode::kRmpc || k.mode == control::Mode::kRejoin) ? 1 : 0;
    s.fallbacks += k.fallback ? 1 : 0;
    if (k.solved) solve_ms.push_back(k.solve_ms);
    p4.push_back(k.p4);
  }
  p4.push_back(p4_final);
  s.time_stopped = stopped * dt;
  s.time_rmpc = rmpc * dt;

  s.solves = static_cast<int>(solve_ms.size());
  s.solve_ms_median = median(solve_ms);
  s.solve_ms_p99 = nearest_rank(solve_ms, 0.99);
  s.solve_ms_max = solve_ms.empty() ? 0.0 : solve_ms.back();  // sorted by the two above
  s.rms_jerk = rms_jerk(p4, dt);
  s.vertical_reversals = vertical_reversals(p4, dt);
}

}  // namespace rmpc::sim
