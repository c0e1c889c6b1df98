#include "rmpc/sim/arm_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rmpc::sim {

double point_cylinder_distance(const Eigen::Vector3d& p, const Eigen::Vector2d& axis, double radius,
                               double height) {
  const double dx = p.x() - axis.x(), dy = p.y() - axis.y();
  const double dr = std::max(0.0, std::sqrt(dx * dx + dy * dy) - radius);
  const double dz = std::max({0.0, p.z() - height, -p.z()});
  return std::sqrt(dr * dr + dz * dz);
}

double segment_cylinder_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector2d& axis, double radius, double height) {
  // In scalars relative to the axis: the search evaluates f some fifty times.
  const double ax = a.x() - axis.x(), ay = a.y() - axis.y(), az = a.z();
  const double dx = b.x() - a.x(), dy = b.y() - a.y(), dz = b.z() - a.z();
  auto f = [&](double s) {
    const double x = ax + s * dx, y = ay + s * dy, z = az + s * dz;
    const double dr = std::max(0.0, std::sqrt(x * x + y * y) - radius);
    const double over = std::max({0.0, z - height, -z});
    return std::sqrt(dr * dr + over * over);
  };
  const double fa = f(0.0), fb = f(1.0);
  if (fa == 0.0 || fb == 0.0) return 0.0;
  // Golden section on the convex f: each step keeps the part of [lo, hi] holding a minimiser.
  constexpr double kInvPhi = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double lo = 0.0, hi = 1.0;
  double c = hi - kInvPhi * (hi - lo), e = lo + kInvPhi * (hi - lo);
  double fc = f(c), fe = f(e);
  while (hi - lo > 1e-10) {
    if (fc <= fe) {
      hi = e, e = c, fe = fc;
      c = hi - kInvPhi * (hi - lo), fc = f(c);
    } else {
      lo = c, c = e, fc = fe;
      e = lo + kInvPhi * (hi - lo), fe = f(e);
    }
  }
  return std::min({fa, fb, fc, fe});
}

double horizontal_distance(const Eigen::Vector3d& p, const Eigen::Vector2d& axis) {
  return std::hypot(p.x() - axis.x(), p.y() - axis.y());
}

double ArmClearance::clearance(const model::ArmPoints<double>& p, const Eigen::Vector2d& axis,
                               double radius, double height, double cutoff) const {
  const Eigen::Vector3d base = Eigen::Vector3d::Zero();
  const Eigen::Vector3d* ends[4] = {&base, &p.p2, &p.p3, &p.p4};
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d &a = *ends[i], &b = *ends[i + 1];
    // The distance is 1-Lipschitz: none of the segment is nearer than its midpoint's distance
    // less half its length.
    const double bound =
        point_cylinder_distance(0.5 * (a + b), axis, radius, height) - 0.5 * (b - a).norm();
    const double limit = std::min(best, cutoff + link_radius_);
    if (bound >= limit) {
      best = std::min(best, std::max(bound, limit));
      continue;
    }
    best = std::min(best, segment_cylinder_distance(a, b, axis, radius, height));
  }
  return best - link_radius_;
}

}  // namespace rmpc::sim
