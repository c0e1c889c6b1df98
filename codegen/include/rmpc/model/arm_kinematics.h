// The arm of the paper, written once as its equations and templated on the scalar, so that the
// code generator (T = codegen::Expr), the simulator and the validator (T = double) share it.
// Joints x = (alpha, beta, gamma, theta): absolute link angles and the base rotation about z.
#pragma once

#include <Eigen/Core>

namespace rmpc::model {

struct LinkLengths {
  double l1 = 2.5;
  double l2 = 2.0;
  double l3 = 1.0;
};

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Joints = Eigen::Matrix<T, 4, 1>;  // alpha, beta, gamma, theta; also their rates

template <class T>
struct ArmPoints {
  Vec3<T> p2;  // end of L1
  Vec3<T> p3;  // end of L2
  Vec3<T> p4;  // end of L3, the end effector
};

// Eqs. (1)-(3), base at the origin.
template <class T>
ArmPoints<T> arm_points(const LinkLengths& L, const Joints<T>& x) {
  using std::cos;
  using std::sin;
  const T &alpha = x[0], &beta = x[1], &gamma = x[2], &theta = x[3];
  const T ct = cos(theta), st = sin(theta);
  ArmPoints<T> p;
  p.p2 << -L.l1 * sin(alpha) * ct, -L.l1 * sin(alpha) * st, L.l1 * cos(alpha);
  p.p3 << p.p2[0] + L.l2 * cos(beta) * ct, p.p2[1] + L.l2 * cos(beta) * st,
      p.p2[2] + L.l2 * sin(beta);
  p.p4 << p.p3[0] + L.l3 * sin(gamma) * ct, p.p3[1] + L.l3 * sin(gamma) * st,
      p.p3[2] - L.l3 * cos(gamma);
  return p;
}

template <class T>
Vec3<T> end_effector(const LinkLengths& L, const Joints<T>& x) {
  return arm_points(L, x).p4;
}

// Eqs. (4)-(10): x_{k+1} = x_k + dt u_k.
template <class T>
Joints<T> euler_step(const Joints<T>& x, const Joints<T>& u, double dt) {
  return x + dt * u;
}

}  // namespace rmpc::model
