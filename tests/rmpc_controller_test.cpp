// Algorithm 1 in the closed loop, on the paper's task with the checked-in package: nothing in
// the way keeps the nominal trajectory; an object crossing the path switches to the RMPC, which
// lifts the end effector above the object's height plus delta_z before it is under the arm and
// rejoins the trajectory afterwards; an object walking into the base stops the arm.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "default_arm_n20.h"
#include "default_arm_whole_n20.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"

namespace {

using rmpc::control::Mode;

rmpc::sim::Scenario paper() {
  return rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/examples/scenarios/paper.toml");
}

rmpc::sim::RunResult run_rmpc(const rmpc::sim::Scenario& sc) {
  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  // No wall-clock budget here: the run must not depend on how loaded the machine is (the
  // budget's fallback is tested on its own below).
  settings.solve_budget_ms = 1e4;
  rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                  RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
  return rmpc::sim::Simulator(sc).run(c);
}

}  // namespace

TEST_CASE("with nothing in the way the RMPC controller follows the nominal trajectory") {
  auto sc = paper();
  sc.objects.clear();
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.cycles_done == sc.task.cycles);
  for (const auto& s : r.samples) CHECK(s.mode == Mode::kNominal);
  const rmpc::control::NominalTrajectory nominal(sc.arm, sc.task);
  CHECK(r.summary.completion_time == Approx(nominal.duration()).margin(0.5));
  CHECK(r.summary.solves == 0);
}

TEST_CASE("an object crossing the path switches to the RMPC, which lifts the arm and rejoins") {
  auto sc = paper();
  // One 2.8 m object timed to cross the end effector's arc (radius 3.5 m) where the first
  // transfer passes theta = 0, walking across it at 0.6 m/s.
  const rmpc::control::NominalTrajectory nominal(sc.arm, sc.task);
  double t_mid = 0.0;
  for (double t = 0.0; t < nominal.cycle_duration(); t += sc.arm.dt)
    if (nominal.phase(t) == rmpc::control::Phase::kTransfer && nominal.x(t)[3] >= 0.0) {
      t_mid = t;
      break;
    }
  REQUIRE(t_mid > 0.0);
  rmpc::sim::Cylinder crossing;
  crossing.v = Eigen::Vector2d(0.0, -0.6);
  crossing.p0 = Eigen::Vector2d(3.5, 0.0) - crossing.v * t_mid;
  crossing.radius = 0.3;
  crossing.height = 2.8;
  sc.objects = {crossing};
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.min_clearance > 0.0);
  CHECK(r.summary.time_rmpc > 0.0);
  // The safety mode took over before the object reached the arm, and lifted the end effector.
  double t_rmpc = -1.0, z_switch = 0.0, z_max = 0.0;
  for (const auto& s : r.samples) {
    if (s.mode != Mode::kRmpc) continue;
    if (t_rmpc < 0) {
      t_rmpc = s.t;
      z_switch = s.p4.z();
    }
    z_max = std::max(z_max, s.p4.z());
  }
  REQUIRE(t_rmpc >= 0.0);
  CHECK(t_rmpc < t_mid);
  CHECK(z_max > z_switch + 0.5);
  CHECK(r.samples.back().mode == Mode::kNominal);  // rejoined, not left in the safety mode
}

TEST_CASE("an object walking into the base stops the arm") {
  const auto sc =
      rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/examples/scenarios/base-intrusion.toml");
  const auto r = run_rmpc(sc);
  CHECK(r.summary.time_stopped > 0.0);
  bool stopped = false;
  for (const auto& s : r.samples) stopped = stopped || s.mode == Mode::kStopped;
  CHECK(stopped);
}

TEST_CASE("a solve over its budget falls back to the previous plan, then to a stop") {
  auto sc = paper();
  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  settings.solve_budget_ms = 1e-6;  // every solve is over budget
  rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                  RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
  sc.max_time = 20.0;
  const auto r = rmpc::sim::Simulator(sc).run(c);
  int solved = 0, fallback = 0;
  for (const auto& s : r.samples) {
    solved += s.solved;
    fallback += s.fallback;
    if (s.fallback) CHECK(s.u.isZero());  // no plan was ever accepted: the safe action is a stop
  }
  CHECK(solved > 0);
  CHECK(fallback == solved);
  CHECK(c.fallbacks() == fallback);
  CHECK(r.summary.fallbacks == fallback);
}

TEST_CASE("a controller made for another problem is refused") {
  const auto sc = paper();
  CHECK_THROWS_WITH(
      rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                    RMPC_SOLVER_PACKAGE(default_arm_n20_)),
      Catch::Contains("not the whole-arm problem"));
  rmpc::control::RmpcSettings bad;
  bad.solve_budget_ms = 0.0;
  CHECK_THROWS_WITH(
      rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                    RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), bad),
      Catch::Contains("budget"));
}
