// ArmInverseKinematics: an end-effector position -> the joints that put P4 there (the inverse of
// eqs. 1-3), with the gripper link L3 at a given angle gamma (0: vertical, P4 straight below P3,
// the picking posture).
//
// In the arm's vertical plane at base rotation theta, P4 sits at the signed horizontal radius
//   rho = -L1 sin(alpha) + L2 cos(beta) + L3 sin(gamma)   along (cos theta, sin theta),
//   z   =  L1 cos(alpha) + L2 sin(beta) - L3 cos(gamma),
// so L1 points at phi1 = alpha + pi/2 and L2 at phi2 = beta from the horizontal: with gamma fixed,
// P3 = P4 - L3 (sin gamma, -cos gamma) is a two-link problem with its two elbow branches. The
// base can face the point (theta = atan2(y, x), rho > 0) or turn its back to it (theta + pi,
// rho < 0); each theta may be shifted by 2 pi. Among the solutions within the joint bounds the one
// with theta closest to theta_ref is taken, then facing the point, then the elbow up (P2 above
// the line from the base to P3).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "rmpc/config/arm_config.h"
#include "rmpc/config/joint_bounds.h"
#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {

class ArmInverseKinematics {
 public:
  ArmInverseKinematics(const model::LinkLengths& links, const config::JointBounds& bounds);
  explicit ArmInverseKinematics(const config::ArmConfig& arm);

  // The joints placing P4 at p (m). Throws std::invalid_argument naming the point when it is out
  // of the arm's reach or no solution lies within the joint bounds (gamma included).
  model::Joints<double> solve(const Eigen::Vector3d& p, double theta_ref = 0.0,
                              double gamma = 0.0) const;
  // The same without throwing: nullopt when solve() would throw.
  std::optional<model::Joints<double>> try_solve(const Eigen::Vector3d& p, double theta_ref = 0.0,
                                                 double gamma = 0.0) const noexcept;

 private:
  enum class Status { kSolved, kOutOfReach, kOutOfBounds };
  Status solve_into(const Eigen::Vector3d& p, double theta_ref, double gamma,
                    model::Joints<double>& out) const noexcept;

  model::LinkLengths links_;
  config::JointBounds bounds_;
};

}  // namespace rmpc::control
