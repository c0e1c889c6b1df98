#include "rmpc/control/arm_envelope.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rmpc::control {
namespace {

// The largest of cos (or sin) over an interval of angles.
double max_cos(const model::Interval& i) {
  if (i.lower <= 0.0 && 0.0 <= i.upper) return 1.0;
  return std::max(std::cos(i.lower), std::cos(i.upper));
}
double max_sin(const model::Interval& i) {
  constexpr double kHalfPi = 1.5707963267948966;
  if (i.lower <= kHalfPi && kHalfPi <= i.upper) return 1.0;
  return std::max(std::sin(i.lower), std::sin(i.upper));
}

// The smallest radius about the base that holds the whole arm (P2, P3 and P4, so every link) for
// some joint angles within the bounds, on a grid fine enough for a safety margin's accuracy.
double smallest_retract_radius(const config::ArmConfig& arm) {
  constexpr int kGrid = 48;
  const auto& b = arm.joint_bounds;
  const auto at = [](const model::Interval& i, int j) {
    return i.lower + (i.upper - i.lower) * j / (kGrid - 1);
  };
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < kGrid; ++a)
    for (int be = 0; be < kGrid; ++be)
      for (int g = 0; g < kGrid; ++g) {
        const double r2 = -arm.links.l1 * std::sin(at(b.alpha, a));
        const double r3 = r2 + arm.links.l2 * std::cos(at(b.beta, be));
        const double r4 = r3 + arm.links.l3 * std::sin(at(b.gamma, g));
        best = std::min(best, std::max({std::abs(r2), std::abs(r3), std::abs(r4)}));
      }
  return best;
}

}  // namespace

ArmEnvelope arm_envelope(const config::ArmConfig& arm) {
  return {arm.links.l1 * max_cos(arm.joint_bounds.alpha) +
              arm.links.l2 * max_sin(arm.joint_bounds.beta),
          smallest_retract_radius(arm)};
}

}  // namespace rmpc::control
