#include "rmpc/control/arm_footprint.h"

#include <algorithm>

namespace rmpc::control {

FootprintDistance segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d nearest = a + t * ab;
  return {(nearest - q).norm(), nearest};
}

FootprintDistance footprint_distance(const model::ArmPoints<double>& arm,
                                     const Eigen::Vector2d& q) {
  const Eigen::Vector2d p2 = arm.p2.head<2>(), p3 = arm.p3.head<2>(), p4 = arm.p4.head<2>();
  FootprintDistance best = segment_distance(q, Eigen::Vector2d::Zero(), p2);
  for (const FootprintDistance& d : {segment_distance(q, p2, p3), segment_distance(q, p3, p4)})
    if (d.distance < best.distance) best = d;
  return best;
}

bool links_clear(const model::ArmPoints<double>& arm, const Eigen::Vector2d& q, double reach,
                 double top) {
  const Eigen::Vector3d base = Eigen::Vector3d::Zero();
  const Eigen::Vector3d* ends[] = {&base, &arm.p2, &arm.p3, &arm.p4};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d &a = *ends[i], &b = *ends[i + 1];
    if (segment_distance(q, a.head<2>(), b.head<2>()).distance < reach &&
        std::min(a.z(), b.z()) < top)
      return false;
  }
  return true;
}

}  // namespace rmpc::control
