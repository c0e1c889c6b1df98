// FeasibleSet: the set X of eq. (19) with the joint bounds (11)-(14) and the input set U of
// eqs. (15)-(17): reach x4^2 + y4^2 <= R_arm^2 and z_min <= z4 <= z_max at the end effector.
// The residuals are templated on the scalar: <= 0 means satisfied.
#pragma once

#include <array>

#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/interval.h"

namespace rmpc::model {

struct FeasibleSet {
  std::array<Interval, 4> joints;  // alpha, beta, gamma, theta (rad)
  std::array<Interval, 4> rates;   // their rates (rad/s)
  double reach_radius = 0.0;       // R_arm (m)
  double floor = 0.0;              // z_min (m)
  double ceiling = 0.0;            // z_max (m)
};

// x4^2 + y4^2 - R^2 <= 0: the end effector within the turning radius R.
template <class T>
T reach_residual(const Vec3<T>& p4, const T& radius) {
  return p4[0] * p4[0] + p4[1] * p4[1] - radius * radius;
}

// z_floor - z4 <= 0 and z4 - z_max <= 0.
template <class T>
T floor_residual(const Vec3<T>& p4, const T& floor) {
  return floor - p4[2];
}
template <class T>
T ceiling_residual(const Vec3<T>& p4, double ceiling) {
  return p4[2] - ceiling;
}

}  // namespace rmpc::model
