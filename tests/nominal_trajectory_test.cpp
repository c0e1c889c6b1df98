// NominalTrajectory: bounds, dwells, continuity, durations and the phase sequence of the test
// task on the default arm.
#include "rmpc/control/nominal_trajectory.h"

#include <catch2/catch.hpp>

#include "control_fixtures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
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

TEST_CASE("every sample is within the joint bounds, the rate bounds with the margin, and X",
          "[trajectory]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  const auto joints = arm.joint_bounds.as_array();
  const auto rates = arm.rate_bounds.as_array();
  double ratio = 0.0;
  REQUIRE(tr.sample_count() == static_cast<int>(std::lround(tr.duration() / arm.dt)) + 1);
  for (int k = 0; k < tr.sample_count(); ++k) {
    const double s = k * arm.dt;
    const Joints x = tr.x(s), u = tr.u(s);
    CAPTURE(k, x.transpose(), u.transpose());
    for (int i = 0; i < 4; ++i) {
      const auto j = static_cast<std::size_t>(i);
      CHECK(joints[j].contains(x[i]));
      CHECK(std::abs(u[i]) <= 0.9 * rate_limit(rates[j], u[i]) + 1e-12);
      if (u[i] != 0.0) ratio = std::max(ratio, std::abs(u[i]) / rate_limit(rates[j], u[i]));
    }
    const Eigen::Vector3d p4 = rmpc::model::end_effector(arm.links, x);
    CHECK(p4.head<2>().norm() <= arm.r_arm);
    CHECK(p4.z() >= arm.z_min);
    CHECK(p4.z() <= arm.z_max);
  }
  CHECK(tr.max_rate_ratio() == Approx(ratio));
  CHECK(tr.max_rate_ratio() <= 0.9 + 1e-12);
  CHECK(tr.max_rate_ratio() > 0.8);  // the shortest duration: close to the margin
  CHECK(tr.u(tr.duration()) == Joints::Zero());

  // A tighter margin, a slower trajectory.
  const NominalTrajectory slow(arm, test_task(), 0.5);
  CHECK(slow.max_rate_ratio() <= 0.5 + 1e-12);
  CHECK(slow.duration() > tr.duration());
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

TEST_CASE("the motion is continuous, starts and ends each move at rest, and is Euler-exact",
          "[trajectory]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task());
  const double dt = arm.dt;
  // Euler with the sampled rates reproduces the samples.
  for (int k = 0; k + 1 < tr.sample_count(); ++k)
    CHECK((tr.sample(k) + dt * tr.u(k * dt) - tr.sample(k + 1)).norm() < 1e-12);
  // x(s) between samples: no jumps, at most the peak rate times the step.
  const double h = dt / 7.0;
  for (double s = 0.0; s < tr.duration(); s += h)
    CHECK((tr.x(s + h) - tr.x(s)).lpNorm<Eigen::Infinity>() <= 1.0 * h + 1e-12);
  // Each move leaves and reaches its waypoints at a small rate (the quintic's zero end rates),
  // and consecutive segments meet.
  const auto& segs = tr.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& seg = segs[i];
    CAPTURE(i, rmpc::control::phase_name(seg.phase));
    CHECK((tr.x(seg.start) - seg.from).norm() < 1e-12);
    CHECK((tr.x(seg.end) - seg.to).norm() < 1e-12);
    if (i + 1 < segs.size()) CHECK(segs[i + 1].from == seg.to);
    if (seg.steps >= 4) {
      const double first = tr.u(seg.start).lpNorm<Eigen::Infinity>();
      const double peak = tr.u(0.5 * (seg.start + seg.end)).lpNorm<Eigen::Infinity>();
      CHECK(first < 0.25 * peak + 1e-12);
    }
  }
}

TEST_CASE("each move lasts the shortest whole number of samples within the margin",
          "[trajectory]") {
  const auto& arm = default_arm();
  const PickAndPlaceTask task = test_task();
  const NominalTrajectory tr(arm, task);
  const auto rates = arm.rate_bounds.as_array();
  for (const auto& seg : tr.segments()) {
    CAPTURE(rmpc::control::phase_name(seg.phase), seg.cycle);
    CHECK(seg.end - seg.start == Approx(seg.steps * arm.dt));
    if (seg.phase == Phase::kPick || seg.phase == Phase::kPlace) continue;
    double t_min = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double d = seg.to[i] - seg.from[i];
      t_min = std::max(t_min, 15.0 / 8.0 * std::abs(d) /
                                  (0.9 * rate_limit(rates[static_cast<std::size_t>(i)], d)));
    }
    CHECK(seg.steps * arm.dt >= t_min - 1e-9);
    CHECK((seg.steps - 1) * arm.dt < t_min);
  }
  CHECK(tr.duration() == Approx(task.cycles * tr.cycle_duration()));
  // The default arm's figures for this task (reported in the docs).
  CHECK(tr.cycle_duration() > 15.0);
  CHECK(tr.cycle_duration() < 25.0);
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
