// ArmClearance: the whole arm against a vertical cylinder. The arm is three capsules of radius
// link_radius around the segments P1-P2, P2-P3 and P3-P4 (P1 the base at the origin); an object
// is the solid cylinder of axis (x, y), radius r, from z = 0 to z = height. The clearance is the
// exact minimum distance from the segments to the solid minus link_radius: <= 0 means contact
// (the distance is 0 for a segment that enters the solid, so the clearance bottoms out at
// -link_radius).
#pragma once

#include <Eigen/Core>
#include <limits>

#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/cylinder.h"

namespace rmpc::sim {

// Euclidean distance from p to the solid cylinder (0 inside or on it).
double point_cylinder_distance(const Eigen::Vector3d& p, const Eigen::Vector2d& axis, double radius,
                               double height);

// Minimum distance from the segment a-b to the solid cylinder. The distance to a convex set is
// convex along the segment, so a golden-section search over the segment parameter (to 1e-10 of
// the segment's length) with both end points checked finds it.
double segment_cylinder_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector2d& axis, double radius, double height);

// Horizontal distance between a point (the end effector) and an object's axis, the d of the
// speed-and-separation baseline (eq. 28).
double horizontal_distance(const Eigen::Vector3d& p, const Eigen::Vector2d& axis);

class ArmClearance {
 public:
  ArmClearance(const model::LinkLengths& links, double link_radius)
      : links_(links), link_radius_(link_radius) {}

  // The smallest clearance of the three capsules. It is exact when below `cutoff`; otherwise the
  // result is some value >= cutoff (capsules that cannot come below it are not searched).
  double clearance(const model::ArmPoints<double>& p, const Eigen::Vector2d& axis, double radius,
                   double height, double cutoff = std::numeric_limits<double>::infinity()) const;
  double clearance(const model::Joints<double>& x, const Eigen::Vector2d& axis, double radius,
                   double height) const {
    return clearance(model::arm_points(links_, x), axis, radius, height);
  }
  // Against an object where it is at time t (whether present or not).
  double clearance(const model::Joints<double>& x, const Cylinder& c, double t) const {
    return clearance(x, c.position(t), c.radius, c.height);
  }

  const model::LinkLengths& links() const { return links_; }
  double link_radius() const { return link_radius_; }

 private:
  model::LinkLengths links_;
  double link_radius_;
};

}  // namespace rmpc::sim
