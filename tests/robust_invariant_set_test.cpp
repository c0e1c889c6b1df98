// RobustInvariantSet: the worst-case timing, hand cases of the steps to safety, monotonicity and
// the check of the test task's nominal trajectory.
#include "rmpc/control/robust_invariant_set.h"

#include <catch2/catch.hpp>

#include "control_fixtures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/arm_inverse_kinematics.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/pick_and_place_task.h"
#include "rmpc/model/arm_kinematics.h"

using rmpc::control::ArmInverseKinematics;
using rmpc::control::NominalTrajectory;
using rmpc::control::Phase;
using rmpc::control::PickAndPlaceTask;
using rmpc::control::RobustInvariantSet;
using rmpc::control::RobustInvariantSetParameters;
using Joints = rmpc::model::Joints<double>;

namespace {

using rmpc::testing::default_arm;
using rmpc::testing::test_task;

RobustInvariantSetParameters with_height(double h) {
  RobustInvariantSetParameters p;
  p.object_height = h;
  return p;
}

double rho4(const rmpc::config::ArmConfig& arm, const Joints& x) {
  const auto p = rmpc::model::end_effector(arm.links, x);
  return p.x() * std::cos(x[3]) + p.y() * std::sin(x[3]);
}

// Samples from x to y at the rate bounds, joint by joint.
int samples_between(const rmpc::config::ArmConfig& arm, const Joints& x, const Joints& y) {
  const auto rates = arm.rate_bounds.as_array();
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    const double d = y[i] - x[i];
    if (std::abs(d) < 1e-12) continue;
    const auto& r = rates[static_cast<std::size_t>(i)];
    const double limit = d > 0.0 ? r.upper : -r.lower;
    n = std::max(n, static_cast<int>(std::ceil(std::abs(d) / (limit * arm.dt) - 1e-9)));
  }
  return n;
}

}  // namespace

TEST_CASE("the worst object's arrival gives the available samples", "[z]") {
  const auto& arm = default_arm();
  // (8 - 5 - 0.4) m at (1.5 + 0.3) m/s: 1.44 s, 14 samples.
  const RobustInvariantSet z(arm, with_height(2.0));
  CHECK(z.warning_time() == Approx(2.6 / 1.8));
  CHECK(z.available_steps() == 14);
  CHECK(z.required_height() == Approx(2.1));

  RobustInvariantSetParameters slow = with_height(2.0);
  slow.object_speed = 0.1;  // 6.5 s, but the RMPC plans N = 20 samples
  CHECK(RobustInvariantSet(arm, slow).available_steps() == arm.horizon);
  RobustInvariantSetParameters fast = with_height(2.0);
  fast.object_speed = 10.0;  // 2.6 / 10.3 s
  CHECK(RobustInvariantSet(arm, fast).available_steps() == 2);
  RobustInvariantSetParameters inside = with_height(2.0);
  inside.detection_radius = 4.0;  // detected only inside the reach disc
  CHECK(RobustInvariantSet(arm, inside).available_steps() == 0);
  RobustInvariantSetParameters margin = with_height(2.0);
  margin.clearance = 0.1;
  CHECK(RobustInvariantSet(arm, margin).required_height() == Approx(2.2));

  RobustInvariantSetParameters bad = with_height(2.0);
  bad.grid = 1;
  CHECK_THROWS_AS(RobustInvariantSet(arm, bad), std::invalid_argument);
  bad = with_height(-1.0);
  CHECK_THROWS_AS(RobustInvariantSet(arm, bad), std::invalid_argument);
}

TEST_CASE("an arm already above the tallest object needs no sample", "[z]") {
  const auto& arm = default_arm();
  const Joints home = ArmInverseKinematics(arm).solve({3.5, 0.0, 1.5});  // P4 at 1.5 m
  const RobustInvariantSet z(arm, with_height(1.0));
  CHECK(z.steps_to_safety(home) == 0);
  CHECK(z.safe_configuration(home) == home);
  for (int k = 0; k <= z.available_steps(); ++k) CHECK(z.contains(home, k));
  CHECK_FALSE(z.contains(home, z.available_steps() + 1));
  CHECK_FALSE(z.contains(home, -1));
}

TEST_CASE("a hand case: only beta can lift the arm", "[z]") {
  // alpha = 0 and gamma = pi/2 are fixed by their bounds: P2 = (0, 2.5), P4 = P3 + (1, 0), so
  // z4 = z3 = 2.5 + 2 sin(beta) and rho4 = 2 cos(beta) + 1. From beta = -1 (z4 = 0.82 m) the
  // arm clears 2.4 + 0.1 = 2.5 m at beta = 0: 1 rad at 0.8 rad/s, 1.25 s, 13 samples.
  rmpc::config::ArmConfig arm = default_arm();
  arm.joint_bounds.alpha = {0.0, 0.0};
  arm.joint_bounds.gamma = {std::numbers::pi / 2, std::numbers::pi / 2};
  const Joints x(0.0, -1.0, std::numbers::pi / 2, 0.3);
  const RobustInvariantSet z(arm, with_height(2.4));
  CHECK(z.steps_to_safety(x) == 13);
  RobustInvariantSetParameters p4_only = with_height(2.4);
  p4_only.lift_elbow = false;
  CHECK(RobustInvariantSet(arm, p4_only).steps_to_safety(x) == 13);
  const auto y = z.safe_configuration(x);
  REQUIRE(y);
  CHECK((*y)[3] == x[3]);
  CHECK((*y)[1] >= -1e-9);
  CHECK(samples_between(arm, x, *y) <= 13);
  // 13 samples > the 14 - 2 left at k = 2.
  CHECK(z.contains(x, 1));
  CHECK_FALSE(z.contains(x, 2));
  // Beyond beta's reach (z3 <= 2.5 + 2 sin 1.4 = 4.47 m): no lifted configuration.
  CHECK(RobustInvariantSet(arm, with_height(4.5)).steps_to_safety(x) == std::nullopt);
  CHECK_FALSE(RobustInvariantSet(arm, with_height(4.5)).contains(x));
}

TEST_CASE("the default arm at the pick: the count the rate bounds allow", "[z]") {
  const auto& arm = default_arm();
  const Joints pick = ArmInverseKinematics(arm).solve({0.0, 3.6, 0.5}, std::numbers::pi / 2);
  const RobustInvariantSet z(arm, with_height(2.0));
  const std::optional<int> n = z.steps_to_safety(pick);
  REQUIRE(n);
  // P4 rises at most (L1 + L2 + L3) * 0.8 m/s = 0.44 m per sample: 1.6 m take at least 4.
  CHECK(*n >= 4);
  // beta alone (with gamma keeping the radius) would take 11.
  CHECK(*n <= 11);
  // The target found is lifted, as far out, at the same theta, within the joint bounds, and
  // reachable in n samples.
  const auto y = z.safe_configuration(pick);
  REQUIRE(y);
  const auto pts = rmpc::model::arm_points(arm.links, *y);
  CHECK(pts.p4.z() >= z.required_height() - 1e-9);
  CHECK(pts.p3.z() >= z.required_height() - 1e-9);
  CHECK(rho4(arm, *y) >= rho4(arm, pick) - 1e-9);
  CHECK((*y)[3] == pick[3]);
  CHECK(z.in_feasible_set(*y));
  CHECK(samples_between(arm, pick, *y) <= *n);
  // A finer search finds at most one sample less.
  RobustInvariantSetParameters fine = with_height(2.0);
  fine.grid = 65;
  const std::optional<int> n_fine = RobustInvariantSet(arm, fine).steps_to_safety(pick);
  REQUIRE(n_fine);
  CHECK(*n_fine <= *n);
  CHECK(*n_fine >= *n - 1);
  CHECK(*n == 8);  // the figure of the docs
}

TEST_CASE("the steps grow with the object's height and Z_k shrinks with k", "[z]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  for (int k = 0; k < tr.sample_count(); k += 7) {
    const Joints& x = tr.sample(k);
    CAPTURE(k, x.transpose());
    int previous = 0;
    for (double h = 0.5; h <= 3.2; h += 0.3) {
      const RobustInvariantSet z(arm, with_height(h));
      const std::optional<int> n = z.steps_to_safety(x);
      REQUIRE(n);
      CHECK(*n >= previous);
      previous = *n;
      for (int stage = 1; stage < arm.horizon; ++stage)
        if (z.contains(x, stage)) CHECK(z.contains(x, stage - 1));
    }
  }
  // Along the lift from the pick the arm only gets closer to safety.
  const RobustInvariantSet z(arm, with_height(2.5));
  const auto& lift = tr.segments()[3];
  REQUIRE(lift.phase == Phase::kLift);
  int previous = 1 << 20;
  for (int k = lift.first_step; k <= lift.first_step + lift.steps; ++k) {
    const int n = z.steps_to_safety(tr.sample(k)).value();
    CHECK(n <= previous);
    previous = n;
  }
  // States outside X are not in Z.
  Joints below = tr.sample(0);
  below[0] = -2.0;  // beyond alpha's bounds
  CHECK_FALSE(z.in_feasible_set(below));
  CHECK_FALSE(z.contains(below));
}

TEST_CASE("the test task's nominal trajectory stays in Z up to 2.8 m objects", "[z]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  CHECK_FALSE(RobustInvariantSet(arm, with_height(2.0)).first_exit(tr));
  CHECK_FALSE(RobustInvariantSet(arm, with_height(2.8)).first_exit(tr));  // the paper's lowest
  // 3 m objects: the descent to the pick leaves Z (the low pick needs 15 > 14 samples).
  const std::optional<double> exit = RobustInvariantSet(arm, with_height(3.0)).first_exit(tr);
  REQUIRE(exit);
  CHECK(tr.phase(*exit) == Phase::kDescend);
  CHECK(tr.cycle(*exit) == 0);
  // Taller than home's reach in the time: outside from the start.
  CHECK(RobustInvariantSet(arm, with_height(3.5)).first_exit(tr) == 0.0);
}

TEST_CASE("retracting inside a radius is an escape too", "[z]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  RobustInvariantSetParameters lift_only = with_height(3.7);
  RobustInvariantSetParameters either = lift_only;
  either.retract_radius = 2.35;  // paths 2.9 m from the base, less 0.3 + 0.1 + 0.15 m
  const RobustInvariantSet z_lift(arm, lift_only), z(arm, either);
  CHECK(z.retract_radius() == 2.35);
  // Lifting over 3.7 m objects alone cannot be done in time from the low pick; pulling in can.
  CHECK(z_lift.first_exit(tr));
  CHECK_FALSE(z.first_exit(tr));
  for (int k = 0; k < tr.sample_count(); k += 5) {
    const Joints& x = tr.sample(k);
    CAPTURE(k);
    const std::optional<int> n = z.steps_to_safety(x);
    REQUIRE(n);
    if (const std::optional<int> n_lift = z_lift.steps_to_safety(x)) CHECK(*n <= *n_lift);
    // The target is lifted or has all of P2, P3 and P4 within the radius, and is reachable.
    const auto y = z.safe_configuration(x);
    REQUIRE(y);
    CHECK(z.in_feasible_set(*y));
    CHECK((*y)[3] == x[3]);
    CHECK(samples_between(arm, x, *y) <= *n);
    const auto p = rmpc::model::arm_points(arm.links, *y);
    const bool lifted = p.p3.z() >= z.required_height() - 1e-9 &&
                        p.p4.z() >= z.required_height() - 1e-9 &&
                        rho4(arm, *y) >= rho4(arm, x) - 1e-9;
    const bool retracted = p.p2.head<2>().norm() <= 2.35 + 1e-9 &&
                           p.p3.head<2>().norm() <= 2.35 + 1e-9 &&
                           p.p4.head<2>().norm() <= 2.35 + 1e-9;
    CHECK((lifted || retracted));
  }
  // An arm tucked in about the base is safe as it stands.
  ArmInverseKinematics ik(arm);
  const auto tucked = ik.try_solve(Eigen::Vector3d(1.0, 0.0, 2.5));
  REQUIRE(tucked);
  CHECK(z.steps_to_safety(*tucked) == 0);
  either.retract_radius = -1.0;
  CHECK_THROWS_AS(RobustInvariantSet(arm, either), std::invalid_argument);
}
