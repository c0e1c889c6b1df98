// ArmInverseKinematics against the forward kinematics of eqs. 1-3 (model::arm_points).
#include "rmpc/control/arm_inverse_kinematics.h"

#include <catch2/catch.hpp>

#include "control_fixtures.h"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "rmpc/config/arm_config.h"
#include "rmpc/model/arm_kinematics.h"

using rmpc::control::ArmInverseKinematics;
using Joints = rmpc::model::Joints<double>;

namespace {

using rmpc::testing::default_arm;
using rmpc::testing::test_task;

bool within_bounds(const rmpc::config::JointBounds& b, const Joints& x) {
  const auto a = b.as_array();
  for (int i = 0; i < 4; ++i)
    if (!a[static_cast<std::size_t>(i)].contains(x[i])) return false;
  return true;
}

// The error's message, for the checks on what it names.
std::string message_of(const ArmInverseKinematics& ik, const Eigen::Vector3d& p) {
  try {
    ik.solve(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the task's points are reachable with the gripper vertical", "[ik]") {
  const auto& arm = default_arm();
  const ArmInverseKinematics ik(arm);
  const Eigen::Vector3d points[] = {{3.5, 0.0, 1.5},  {0.0, 3.8, 0.5},  {0.0, 3.6, 0.5},
                                    {0.0, 3.6, 1.5},  {2.5, -2.5, 0.5}, {2.5, -2.5, 1.5},
                                    {-3.0, 2.0, 0.5}, {0.0, -4.0, 0.3}};
  for (const Eigen::Vector3d& p : points) {
    CAPTURE(p.transpose());
    const Joints x = ik.solve(p, std::atan2(p.y(), p.x()));
    const auto pts = rmpc::model::arm_points(arm.links, x);
    CHECK((pts.p4 - p).norm() < 1e-9);
    CHECK(within_bounds(arm.joint_bounds, x));
    CHECK(x[2] == 0.0);  // gamma = 0: P4 straight below P3
    CHECK((pts.p3 - pts.p4 - Eigen::Vector3d(0.0, 0.0, arm.links.l3)).norm() < 1e-9);
    CHECK(std::abs(x[3] - std::atan2(p.y(), p.x())) < 1e-9);
  }
  // Pick-height reach: radius 3.8 at z = 0.5, but not with the gripper 1 m higher.
  CHECK(ik.try_solve({0.0, 3.8, 1.5}) == std::nullopt);
}

TEST_CASE("random joints round-trip through the forward kinematics", "[ik]") {
  const auto& arm = default_arm();
  const ArmInverseKinematics ik(arm);
  std::mt19937 rng(7);
  const auto draw = [&rng](const rmpc::model::Interval& b) {
    return std::uniform_real_distribution<double>(b.lower, b.upper)(rng);
  };
  int solved = 0;
  for (int n = 0; n < 2000; ++n) {
    const double gamma = n % 2 == 0 ? 0.0 : draw(arm.joint_bounds.gamma);
    const Joints x(draw(arm.joint_bounds.alpha), draw(arm.joint_bounds.beta), gamma,
                   draw(arm.joint_bounds.theta));
    const Eigen::Vector3d p = rmpc::model::end_effector(arm.links, x);
    CAPTURE(x.transpose(), p.transpose());
    // A solution exists (x is one); the one found may be the other elbow or face the other way.
    const std::optional<Joints> y = ik.try_solve(p, x[3], gamma);
    REQUIRE(y);
    CHECK((rmpc::model::end_effector(arm.links, *y) - p).norm() < 1e-8);
    CHECK(within_bounds(arm.joint_bounds, *y));
    CHECK(std::abs((*y)[2] - gamma) < 1e-12);
    ++solved;
  }
  CHECK(solved == 2000);
}

TEST_CASE("the branch choices: theta near the reference, the elbow up", "[ik]") {
  const auto& arm = default_arm();
  const ArmInverseKinematics ik(arm);
  const Eigen::Vector3d behind(-3.5, 0.0, 1.0);  // on the seam of [-pi, pi]
  CHECK(ik.solve(behind, 3.0)[3] == Approx(std::numbers::pi));
  CHECK(ik.solve(behind, -3.0)[3] == Approx(-std::numbers::pi));

  // Where both elbows are within the bounds, P2 lies above the line from the base to P3.
  const Eigen::Vector3d near(2.5, 0.0, 2.5);  // P3 at (2.5, 3.5): both elbows fit
  const Joints x = ik.solve(near);
  const auto pts = rmpc::model::arm_points(arm.links, x);
  const double cross = pts.p3.x() * pts.p2.z() - pts.p3.z() * pts.p2.x();
  CHECK(cross > 0.0);
  CHECK((pts.p4 - near).norm() < 1e-9);
}

TEST_CASE("unreachable points and points beyond the bounds are refused by name", "[ik]") {
  const auto& arm = default_arm();
  const ArmInverseKinematics ik(arm);
  const std::string far = message_of(ik, {6.0, 0.0, 1.0});
  CHECK(far.find("(6, 0, 1)") != std::string::npos);
  CHECK(far.find("out of the arm's reach") != std::string::npos);

  // Facing +y needs theta = pi/2 and reaching back from -y needs -pi/2: neither in [-0.5, 0.5].
  auto narrow = arm.joint_bounds;
  narrow.theta = {-0.5, 0.5};
  const ArmInverseKinematics ik_narrow(arm.links, narrow);
  const std::string beyond = message_of(ik_narrow, {0.0, 3.6, 0.5});
  CHECK(beyond.find("(0, 3.6, 0.5)") != std::string::npos);
  CHECK(beyond.find("joint bounds") != std::string::npos);
  CHECK(ik_narrow.try_solve({3.6, 0.0, 0.5}));

  // A gripper angle outside gamma's bounds.
  CHECK_THROWS_AS(ik.solve({3.5, 0.0, 1.5}, 0.0, -0.5), std::invalid_argument);
  CHECK_FALSE(ik.try_solve({0.0, 0.0, 9.0}));
}
