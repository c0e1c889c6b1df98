// NominalTrajectory: bounds, dwells, continuity, synchronised moves, durations and the phase
// sequence of the test task on the default arm.
#include "rmpc/control/nominal_trajectory.h"

#include <catch2/catch.hpp>

#include "control_fixtures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/pick_and_place_task.h"
#include "rmpc/model/arm_kinematics.h"

using rmpc::control::NominalTrajectory;
using rmpc::control::Phase;
using rmpc::control::PickAndPlaceTask;
using Joints = rmpc::model::Joints<double>;

namespace {

using rmpc::testing::default_arm;
using rmpc::testing::test_task;

double rate_limit(const rmpc::model::Interval& r, double u) {
  return u >= 0.0 ? r.upper : -r.lower;
}

std::string message_of(const PickAndPlaceTask& task) {
  try {
    NominalTrajectory tr(default_arm(), task);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("every sample is within the joint bounds, the rate and acceleration bounds, and X",
          "[trajectory]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  const auto joints = arm.joint_bounds.as_array();
  const auto rates = arm.rate_bounds.as_array();
  const double dt = arm.dt;
  double ratio = 0.0, acceleration = 0.0, jerk = 0.0;
  Joints before = Joints::Zero(), change_before = Joints::Zero();  // at rest before s = 0
  REQUIRE(tr.sample_count() == static_cast<int>(std::lround(tr.duration() / dt)) + 1);
  for (int k = 0; k < tr.sample_count(); ++k) {
    const double s = k * dt;
    const Joints x = tr.x(s), u = tr.u(s);
    const Joints change = u - before;
    CAPTURE(k, x.transpose(), u.transpose());
    for (int i = 0; i < 4; ++i) {
      const auto j = static_cast<std::size_t>(i);
      CHECK(joints[j].contains(x[i]));
      CHECK(std::abs(u[i]) <= rate_limit(rates[j], u[i]) + 1e-12);
      CHECK(std::abs(change[i]) <= arm.acceleration_bounds[j] * dt + 1e-12);
      if (u[i] != 0.0) ratio = std::max(ratio, std::abs(u[i]) / rate_limit(rates[j], u[i]));
      acceleration =
          std::max(acceleration, std::abs(change[i]) / (arm.acceleration_bounds[j] * dt));
      jerk = std::max(jerk, std::abs(change[i] - change_before[i]) / (dt * dt));
    }
    before = u;
    change_before = change;
    const Eigen::Vector3d p4 = rmpc::model::end_effector(arm.links, x);
    CHECK(p4.head<2>().norm() <= arm.r_arm);
    CHECK(p4.z() >= arm.z_min);
    CHECK(p4.z() <= arm.z_max);
  }
  CHECK(tr.u(tr.duration()) == Joints::Zero());
  CHECK(tr.max_rate_ratio() == Approx(ratio));
  CHECK(tr.max_acceleration_ratio() == Approx(acceleration));
  CHECK(tr.max_jerk() == Approx(jerk));
  // Time-optimal: some joint reaches its rate bound and some its acceleration bound, nearly.
  CHECK(tr.max_rate_ratio() <= 1.0 + 1e-12);
  CHECK(tr.max_rate_ratio() > 0.95);
  CHECK(tr.max_acceleration_ratio() <= 1.0 + 1e-12);
  CHECK(tr.max_acceleration_ratio() > 0.95);
  // The rate changes step at most from +a to -a within a sample.
  double a_max = 0.0;
  for (double a : arm.acceleration_bounds) a_max = std::max(a_max, a);
  CHECK(tr.max_jerk() > 0.0);
  CHECK(tr.max_jerk() <= 2.0 * a_max / dt + 1e-9);

  // A tighter margin, a slower trajectory.
  const NominalTrajectory slow(arm, test_task(), 0.5);
  CHECK(slow.max_rate_ratio() <= 0.5 + 1e-12);
  CHECK(slow.duration() > tr.duration());
}

TEST_CASE("lower acceleration bounds make a slower trajectory, within them", "[trajectory]") {
  rmpc::config::ArmConfig arm = default_arm();
  const NominalTrajectory fast(arm, test_task());
  for (double& a : arm.acceleration_bounds) a *= 0.25;
  const NominalTrajectory slow(arm, test_task());
  CHECK(slow.duration() > fast.duration());
  CHECK(slow.max_acceleration_ratio() <= 1.0 + 1e-12);
  CHECK(slow.max_acceleration_ratio() > 0.9);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    rmpc::config::ArmConfig broken = default_arm();
    broken.acceleration_bounds[2] = bad;
    CAPTURE(bad);
    try {
      NominalTrajectory tr(broken, test_task());
      FAIL("no error");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("acceleration bound of joint 2") != std::string::npos);
    }
  }
}

TEST_CASE("the end effector is at the pick and the place during the dwells", "[trajectory]") {
  const auto& arm = default_arm();
  const PickAndPlaceTask task = test_task();
  const NominalTrajectory tr(arm, task);
  int dwells = 0;
  for (const auto& seg : tr.segments()) {
    if (seg.phase != Phase::kPick && seg.phase != Phase::kPlace) continue;
    ++dwells;
    CHECK(seg.steps == 5);  // 0.5 s at dt = 0.1
    const Eigen::Vector3d& target = seg.phase == Phase::kPick ? task.pick : task.place;
    for (double s = seg.start; s <= seg.end + 1e-9; s += 0.25 * arm.dt) {
      CAPTURE(s);
      CHECK((rmpc::model::end_effector(arm.links, tr.x(s)) - target).norm() < 1e-9);
    }
    for (int k = seg.first_step; k < seg.first_step + seg.steps; ++k)
      CHECK(tr.u(k * arm.dt) == Joints::Zero());
  }
  CHECK(dwells == 2 * task.cycles);
  // Home at the start and the end of every cycle, above the pick after the approach.
  const auto p4 = [&](double s) { return rmpc::model::end_effector(arm.links, tr.x(s)); };
  CHECK((p4(0.0) - task.home).norm() < 1e-9);
  CHECK((p4(tr.cycle_duration()) - task.home).norm() < 1e-9);
  CHECK((p4(tr.duration()) - task.home).norm() < 1e-9);
  CHECK((p4(tr.segments()[0].end) - (task.pick + Eigen::Vector3d(0, 0, 1.0))).norm() < 1e-9);
  CHECK(tr.start_state() == tr.waypoints().home);
  CHECK(tr.final_state() == tr.waypoints().home);
}

TEST_CASE(
    "the motion is continuous, synchronised, starts and ends each move near rest, and is "
    "Euler-exact",
    "[trajectory]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  const double dt = arm.dt;
  // Euler with the sampled rates reproduces the samples.
  for (int k = 0; k + 1 < tr.sample_count(); ++k)
    CHECK((tr.sample(k) + dt * tr.u(k * dt) - tr.sample(k + 1)).norm() < 1e-12);
  // x(s) between samples: no jumps, at most the fastest rate bound (1 rad/s) times the step.
  const double h = dt / 7.0;
  for (double s = 0.0; s < tr.duration(); s += h)
    CHECK((tr.x(s + h) - tr.x(s)).lpNorm<Eigen::Infinity>() <= 1.0 * h + 1e-12);
  const auto& segs = tr.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& seg = segs[i];
    CAPTURE(i, rmpc::control::phase_name(seg.phase));
    CHECK((tr.x(seg.start) - seg.from).norm() < 1e-12);
    CHECK((tr.x(seg.end) - seg.to).norm() < 1e-12);
    if (i + 1 < segs.size()) CHECK(segs[i + 1].from == seg.to);
    if (seg.steps == 0 || seg.phase == Phase::kPick || seg.phase == Phase::kPlace) continue;
    const Joints delta = seg.to - seg.from;
    for (int k = seg.first_step; k < seg.first_step + seg.steps; ++k) {
      const Joints u = tr.u(k * dt);
      // All joints on the straight line, at the same fraction of their way, each moving from
      // the first sample interval to the last one.
      const double f = (tr.sample(k + 1) - seg.from).dot(delta) / delta.squaredNorm();
      CHECK((tr.sample(k + 1) - (seg.from + f * delta)).norm() < 1e-12);
      for (int j = 0; j < 4; ++j) {
        if (std::abs(delta[j]) < 1e-9) continue;
        CHECK(u[j] * delta[j] > 0.0);
        CHECK((tr.sample(k + 1)[j] - seg.from[j]) / delta[j] == Approx(f).margin(1e-12));
      }
    }
    // Each move leaves and reaches its waypoints within half a rate step of rest.
    const Joints first = tr.u(seg.start), last = tr.u(seg.end - dt);
    for (int j = 0; j < 4; ++j) {
      const double half_step = 0.5 * arm.acceleration_bounds[static_cast<std::size_t>(j)] * dt;
      CHECK(std::abs(first[j]) <= half_step + 1e-12);
      CHECK(std::abs(last[j]) <= half_step + 1e-12);
    }
  }
}

// The time of the continuous trapezoid of s in [0, 1], with ds/dt <= v and |d2s/dt2| <= a.
double trapezoid_time(double v, double a) {
  return v * v / a >= 1.0 ? 2.0 / std::sqrt(a) : 1.0 / v + v / a;
}

TEST_CASE("each move lasts about the continuous trapezoid's time of its tightest joint",
          "[trajectory]") {
  const auto& arm = default_arm();
  const PickAndPlaceTask task = test_task();
  const NominalTrajectory tr(arm, task);
  const auto rates = arm.rate_bounds.as_array();
  for (const auto& seg : tr.segments()) {
    CAPTURE(rmpc::control::phase_name(seg.phase), seg.cycle);
    CHECK(seg.end - seg.start == Approx(seg.steps * arm.dt));
    if (seg.phase == Phase::kPick || seg.phase == Phase::kPlace) continue;
    double v = std::numeric_limits<double>::infinity(), a = v;
    for (int i = 0; i < 4; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const double d = seg.to[i] - seg.from[i];
      if (std::abs(d) < 1e-9) continue;
      v = std::min(v, rate_limit(rates[j], d) / std::abs(d));
      a = std::min(a, arm.acceleration_bounds[j] / std::abs(d));
    }
    const double t = trapezoid_time(v, a);
    CAPTURE(t, seg.steps);
    CHECK(seg.steps * arm.dt >= t - 0.5 * arm.dt);
    CHECK(seg.steps * arm.dt <= t + 1.5 * arm.dt);
  }
  CHECK(tr.duration() == Approx(task.cycles * tr.cycle_duration()));
}

TEST_CASE("the paper's transfer, a turn of the base alone, takes the hand-computed trapezoid",
          "[trajectory]") {
  // paper.toml's task: the pick and the place at radius 3.5 m and height 0.5 m, at -80 and +80
  // degrees, so the transfer turns theta alone by 2 atan2(3.447, 0.608) = 2.7924 rad. With
  // theta's rate bound 1 rad/s and acceleration bound 2 rad/s^2 at dt = 0.1 s the rates ramp by
  // 0.2 rad/s a sample: 0.1, 0.3, 0.5, 0.7, 0.9 rad/s (0.25 rad), then 1 rad/s, and back down
  // (0.25 rad): 23 samples at 1 rad/s cover the 2.2924 rad between, 22 do not. 5 + 23 + 5 = 33
  // samples, 3.3 s; the continuous trapezoid takes 2.7924 / 1 + 1 / 2 = 3.2924 s.
  const auto& arm = default_arm();
  REQUIRE(arm.rate_bounds.theta.upper == 1.0);
  REQUIRE(arm.acceleration_bounds[3] == 2.0);
  REQUIRE(arm.dt == 0.1);
  PickAndPlaceTask task;
  task.home = {1.5, 0.0, 3.0};
  task.pick = {0.608, -3.447, 0.5};
  task.place = {0.608, 3.447, 0.5};
  task.approach_height = 1.0;
  task.dwell = 0.5;
  task.cycles = 3;
  const NominalTrajectory tr(arm, task);
  const auto& transfer = tr.segments()[4];
  REQUIRE(transfer.phase == Phase::kTransfer);
  const Joints delta = transfer.to - transfer.from;
  CHECK(delta.head<3>().norm() < 1e-9);
  CHECK(delta[3] == Approx(2.0 * std::atan2(3.447, 0.608)));
  CHECK(transfer.steps == 33);
  const double expected[] = {0.1, 0.3, 0.5, 0.7, 0.9, 1.0};
  // Scaled down so that the 33 samples end at the place: by 2.7924 / 2.8.
  const double scale = delta[3] / 2.8;
  for (int k = 0; k < 6; ++k) {
    CAPTURE(k);
    CHECK(tr.u((transfer.first_step + k) * arm.dt)[3] == Approx(scale * expected[k]));
    CHECK(tr.u((transfer.first_step + 32 - k) * arm.dt)[3] == Approx(scale * expected[k]));
  }
  CHECK(tr.u((transfer.first_step + 16) * arm.dt)[3] == Approx(scale));
}

TEST_CASE("the phases run in order, twice, with their cycles", "[trajectory]") {
  const NominalTrajectory tr(default_arm(), test_task());
  const std::vector<Phase> one = {Phase::kApproach, Phase::kDescend,  Phase::kPick,
                                  Phase::kLift,     Phase::kTransfer, Phase::kDescend,
                                  Phase::kPlace,    Phase::kLift,     Phase::kReturn};
  const auto& segs = tr.segments();
  REQUIRE(segs.size() == 2 * one.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    CHECK(segs[i].phase == one[i % one.size()]);
    CHECK(segs[i].cycle == static_cast<int>(i / one.size()));
    const double mid = 0.5 * (segs[i].start + segs[i].end);
    CHECK(tr.phase(mid) == segs[i].phase);
    CHECK(&tr.segment(mid) == &segs[i]);
    CHECK(tr.cycle(mid) == segs[i].cycle);
    if (i > 0) CHECK(segs[i].start == Approx(segs[i - 1].end));
  }
  CHECK(tr.phase(-1.0) == Phase::kApproach);
  CHECK(tr.phase(tr.duration() + 1.0) == Phase::kReturn);
  CHECK(tr.cycles_completed(0.5 * tr.cycle_duration()) == 0);
  CHECK(tr.cycles_completed(tr.cycle_duration()) == 1);
  CHECK(tr.cycle(tr.cycle_duration()) == 1);
  CHECK(tr.cycles_completed(tr.duration()) == 2);
  CHECK(tr.cycle(tr.duration()) == 1);
  CHECK(std::string(rmpc::control::phase_name(Phase::kTransfer)) == "transfer");
  CHECK(std::string(rmpc::control::phase_name(Phase::kReturn)) == "return");
}

TEST_CASE("times are clamped and nearest_ahead finds the closest state ahead", "[trajectory]") {
  const NominalTrajectory tr(default_arm(), test_task());
  CHECK(tr.x(-3.0) == tr.start_state());
  CHECK(tr.x(tr.duration() + 3.0) == tr.final_state());
  CHECK(tr.u(tr.duration() + 3.0) == Joints::Zero());

  const auto& transfer = tr.segments()[4];
  const double s_mid = transfer.start + 10 * tr.dt();
  const Joints target = tr.x(s_mid) + Joints(0.0, 0.0, 0.05, 0.0);  // gamma stays 0
  CHECK(tr.nearest_ahead(target, transfer.start, 100.0 * tr.dt()) == Approx(s_mid));
  // A window that ends before s_mid: its last sample is the closest.
  CHECK(tr.nearest_ahead(target, transfer.start, 5.0 * tr.dt()) ==
        Approx(transfer.start + 5 * tr.dt()));
  // Never behind s_from, even when the closest state lies behind.
  CHECK(tr.nearest_ahead(target, s_mid + 0.05, 2.0) >= s_mid + 0.05);
  // The home state repeats: the earliest match from 0 is 0.
  CHECK(tr.nearest_ahead(tr.start_state(), 0.0, tr.duration()) == 0.0);
}

TEST_CASE("tasks that cannot be done are refused by name", "[trajectory]") {
  PickAndPlaceTask far = test_task();
  far.pick = {0.0, 4.6, 0.5};
  CHECK(message_of(far).find("pick-and-place task: above the pick") != std::string::npos);
  PickAndPlaceTask low = test_task();
  low.place = {2.5, -2.5, 0.1};
  const std::string floor = message_of(low);
  CHECK(floor.find("leaves X") != std::string::npos);
  CHECK(floor.find("below the floor") != std::string::npos);
  CHECK(floor.find("descend") != std::string::npos);
  PickAndPlaceTask none = test_task();
  none.cycles = 0;
  CHECK(message_of(none).find("cycles") != std::string::npos);
  CHECK_THROWS_AS(NominalTrajectory(default_arm(), test_task(), 1.5), std::invalid_argument);
}
