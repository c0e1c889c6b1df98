#include "rmpc/sim/run_summary.h"

#include <cmath>
#include <cstddef>
#include <string_view>

namespace rmpc::sim {

RunSummary::Outcome RunSummary::outcome() const {
  const std::string_view why = unfinished;
  if (task_done) return Outcome::kDone;
  if (why.starts_with("blocked")) return Outcome::kBlocked;
  if (why.starts_with("protective stop")) return Outcome::kStopped;
  return Outcome::kTimeRanOut;
}

double rms_jerk(std::span<const Eigen::Vector3d> p, double dt) {
  if (p.size() < 4) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 0; k + 3 < p.size(); ++k)
    sum += (p[k + 3] - 3.0 * p[k + 2] + 3.0 * p[k + 1] - p[k]).squaredNorm();
  const double n = static_cast<double>(p.size() - 3);
  return std::sqrt(sum / n) / (dt * dt * dt);
}

int vertical_reversals(std::span<const Eigen::Vector3d> p, double dt, double threshold) {
  int reversals = 0;
  int last_sign = 0;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    const double vz = (p[k + 1].z() - p[k].z()) / dt;
    if (std::abs(vz) < threshold) continue;
    const int sign = vz > 0.0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign) ++reversals;
    last_sign = sign;
  }
  return reversals;
}

}  // namespace rmpc::sim
