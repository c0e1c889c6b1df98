// ArmFootprint: the arm's links L1, L2, L3 projected on the floor (segments base-P2-P3-P4), and
// the horizontal distance from a point to them. What both controllers measure separation by: an
// object's axis this close to the footprint can be under some link.
#pragma once

#include <Eigen/Core>

#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {

struct FootprintDistance {
  double distance = 0.0;                              // (m)
  Eigen::Vector2d nearest = Eigen::Vector2d::Zero();  // the footprint's nearest point
};

// Horizontal distance from q to the segment [a, b], and its nearest point.
FootprintDistance segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b);

// Horizontal distance from q to the projection of the links of an arm pose.
FootprintDistance footprint_distance(const model::ArmPoints<double>& arm, const Eigen::Vector2d& q);

// Is every link either farther than `reach` from q horizontally, or with both its ends above
// `top`? An object of that reach and height standing at q is then clear of the arm (L1 rises from
// the floor, so only distance clears it).
bool links_clear(const model::ArmPoints<double>& arm, const Eigen::Vector2d& q, double reach,
                 double top);

}  // namespace rmpc::control
