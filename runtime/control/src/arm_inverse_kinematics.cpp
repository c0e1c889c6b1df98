#include "rmpc/control/arm_inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace rmpc::control {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9;  // slack on the bounds and on the reach (rad, m)

// v, or v shifted by a multiple of 2 pi, within the interval (up to kTol, then clamped).
std::optional<double> fit(double v, const model::Interval& b) {
  for (double shift : {0.0, -2.0 * kPi, 2.0 * kPi}) {
    const double w = v + shift;
    if (w >= b.lower - kTol && w <= b.upper + kTol) return b.clamp(w);
  }
  return std::nullopt;
}

}  // namespace

ArmInverseKinematics::ArmInverseKinematics(const model::LinkLengths& links,
                                           const config::JointBounds& bounds)
    : links_(links), bounds_(bounds) {}

ArmInverseKinematics::ArmInverseKinematics(const config::ArmConfig& arm)
    : ArmInverseKinematics(arm.links, arm.joint_bounds) {}

ArmInverseKinematics::Status ArmInverseKinematics::solve_into(
    const Eigen::Vector3d& p, double theta_ref, double gamma,
    model::Joints<double>& out) const noexcept {
  const double l1 = links_.l1, l2 = links_.l2, l3 = links_.l3;
  const std::optional<double> g = fit(gamma, bounds_.gamma);
  const double r = std::hypot(p.x(), p.y());
  const double heading = r > kTol ? std::atan2(p.y(), p.x()) : theta_ref;

  bool reachable = false, found = false;
  double best_dtheta = 0.0;
  for (const double side : {1.0, -1.0}) {  // facing the point, then with the back to it
    const double rho3 = side * r - l3 * std::sin(gamma);
    const double z3 = p.z() + l3 * std::cos(gamma);
    const double d = std::hypot(rho3, z3);
    if (d > l1 + l2 + kTol || d < std::abs(l1 - l2) - kTol || d < kTol) continue;
    reachable = true;
    if (!g) continue;
    const double c = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0);
    const double base_angle = std::atan2(z3, rho3), spread = std::acos(c);
    const std::optional<double> theta =
        fit(side > 0.0 ? heading : heading + kPi, {theta_ref - kPi, theta_ref + kPi});
    for (const double elbow : {1.0, -1.0}) {  // elbow up, then down
      const double phi1 = base_angle + elbow * spread;
      const double beta_raw = std::atan2(z3 - l1 * std::sin(phi1), rho3 - l1 * std::cos(phi1));
      const std::optional<double> alpha = fit(phi1 - kPi / 2.0, bounds_.alpha);
      const std::optional<double> beta = fit(beta_raw, bounds_.beta);
      if (!alpha || !beta || !theta) continue;
      // theta itself: its representative nearest theta_ref, and that one's 2 pi shifts.
      for (double shift : {0.0, -2.0 * kPi, 2.0 * kPi}) {
        const double t = *theta + shift;
        if (t < bounds_.theta.lower - kTol || t > bounds_.theta.upper + kTol) continue;
        const double dtheta = std::abs(t - theta_ref);
        if (!found || dtheta < best_dtheta - kTol) {
          found = true;
          best_dtheta = dtheta;
          out << *alpha, *beta, *g, bounds_.theta.clamp(t);
        }
      }
    }
  }
  if (found) return Status::kSolved;
  return reachable ? Status::kOutOfBounds : Status::kOutOfReach;
}

model::Joints<double> ArmInverseKinematics::solve(const Eigen::Vector3d& p, double theta_ref,
                                                  double gamma) const {
  model::Joints<double> x;
  switch (solve_into(p, theta_ref, gamma, x)) {
    case Status::kSolved:
      return x;
    case Status::kOutOfReach:
      throw std::invalid_argument(fmt::format(
          "inverse kinematics: point ({}, {}, {}) is out of the arm's reach with gamma = {}", p.x(),
          p.y(), p.z(), gamma));
    case Status::kOutOfBounds:
      break;
  }
  throw std::invalid_argument(fmt::format(
      "inverse kinematics: point ({}, {}, {}) has no solution within the joint bounds with "
      "gamma = {}",
      p.x(), p.y(), p.z(), gamma));
}

std::optional<model::Joints<double>> ArmInverseKinematics::try_solve(const Eigen::Vector3d& p,
                                                                     double theta_ref,
                                                                     double gamma) const noexcept {
  model::Joints<double> x;
  if (solve_into(p, theta_ref, gamma, x) == Status::kSolved) return x;
  return std::nullopt;
}

}  // namespace rmpc::control
