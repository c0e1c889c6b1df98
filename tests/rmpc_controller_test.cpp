// Algorithm 1 in the closed loop, on the paper's task with the checked-in package: nothing in
// the way keeps the nominal trajectory; an object crossing the path switches to the RMPC, which
// lifts the end effector above the object's height plus delta_z before it is under the arm and
// rejoins the trajectory afterwards, with either linear solver; an object walking into the base
// stops the arm.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "default_arm_n20.h"
#include "default_arm_whole_n20.h"
#include "limit_malloc.h"
#include "rmpc/control/arm_footprint.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"

namespace {

using rmpc::control::Mode;

rmpc::sim::Scenario paper() {
  return rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/examples/scenarios/paper.toml");
}

rmpc::sim::RunResult run_rmpc(
    const rmpc::sim::Scenario& sc,
    rmpc::control::LinearSolver linear_solver = rmpc::control::LinearSolver::kRmpcLdl) {
  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  // The default, machine-independent iteration budget: the run does not depend on how loaded
  // the machine is (the budgets' fallbacks are tested on their own below).
  settings.linear_solver = linear_solver;
  rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                  RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
  return rmpc::sim::Simulator(sc).run(c);
}

// One object of the given height timed to cross the line theta = 0 at `radius` from the base
// (3.5 m: the end effector's arc) when the first transfer passes it, walking across it at
// `speed`; returns when it is there.
double crossing_at_transfer(rmpc::sim::Scenario& sc, double height, double speed,
                            double radius = 3.5) {
  const rmpc::control::NominalTrajectory nominal(sc.arm, sc.task);
  double t_mid = 0.0;
  for (double t = 0.0; t < nominal.cycle_duration(); t += sc.arm.dt)
    if (nominal.phase(t) == rmpc::control::Phase::kTransfer && nominal.x(t)[3] >= 0.0) {
      t_mid = t;
      break;
    }
  rmpc::sim::Cylinder crossing;
  crossing.v = Eigen::Vector2d(0.0, -speed);
  crossing.p0 = Eigen::Vector2d(radius, 0.0) - crossing.v * t_mid;
  crossing.radius = 0.3;
  crossing.height = height;
  sc.objects = {crossing};
  return t_mid;
}

// The controller's measurement of one object, without its position (each sample sets it), with
// the arm at x: the Euler loops by hand below feed it.
rmpc::control::Measurement measuring(const rmpc::sim::Cylinder& object,
                                     const rmpc::model::Joints<double>& x) {
  rmpc::control::Measurement m;
  m.x = x;
  m.objects.resize(1);
  rmpc::control::ObjectMeasurement& o = m.objects.front();
  o.velocity = object.v;
  o.height = object.height;
  o.radius = object.radius;
  return m;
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

TEST_CASE("an object crossing the path switches to the RMPC, which makes way and rejoins") {
  auto sc = paper();
  const double t_mid = crossing_at_transfer(sc, 2.8, 0.6);
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.min_clearance > 0.0);
  CHECK(r.summary.time_rmpc > 0.0);
  // The safety mode took over before the object reached the arm, and took the end effector off
  // the nominal path (radius 3.5 m, 1.5 m high): lifted, or pulled in to pass in front of it.
  double t_rmpc = -1.0, z_switch = 0.0, z_max = 0.0, r4_min = 1e9;
  for (const auto& s : r.samples) {
    if (s.mode != Mode::kRmpc) continue;
    if (t_rmpc < 0) {
      t_rmpc = s.t;
      z_switch = s.p4.z();
    }
    z_max = std::max(z_max, s.p4.z());
    r4_min = std::min(r4_min, s.p4.head<2>().norm());
  }
  REQUIRE(t_rmpc >= 0.0);
  CHECK(t_rmpc < t_mid);
  CHECK((z_max > z_switch + 0.3 || r4_min < 3.5 - 0.3));
  CHECK(r.samples.back().mode == Mode::kNominal);  // rejoined, not left in the safety mode
}

TEST_CASE("the closed loop behaves the same with MUMPS as with the sparse LDL^T") {
  auto sc = paper();
  const double t_mid = crossing_at_transfer(sc, 2.8, 0.6);
  sc.max_time = t_mid + 8.0;  // the crossing and the rejoin: every RMPC solve of the scenario
  const auto fast = run_rmpc(sc);
  const auto mumps = run_rmpc(sc, rmpc::control::LinearSolver::kMumps);
  REQUIRE(fast.summary.solves > 10);
  CHECK(mumps.summary.solves == fast.summary.solves);
  CHECK(mumps.summary.fallbacks == fast.summary.fallbacks);
  CHECK(mumps.summary.collisions == fast.summary.collisions);
  CHECK(mumps.summary.time_rmpc == Approx(fast.summary.time_rmpc).margin(1e-9));
  // Both solve to the closed loop's tol 1e-6, where the |u| terms leave the optimum flat in
  // places: the plans agree to a fraction of a milliradian, not to the last digit.
  CHECK(mumps.summary.min_clearance == Approx(fast.summary.min_clearance).margin(1e-3));
  REQUIRE(mumps.samples.size() == fast.samples.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < fast.samples.size(); ++i) {
    CHECK(mumps.samples[i].mode == fast.samples[i].mode);
    worst = std::max(worst, (mumps.samples[i].x - fast.samples[i].x).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-3);  // rad
}

TEST_CASE(
    "a low object crossing the transfer: the arm is past or above it in time, never under it") {
  auto sc = paper();
  // Under L2's footprint, on the nominal path at t_mid.
  const double t_mid = crossing_at_transfer(sc, 3.3, 0.3, 3.0);
  const double top = sc.objects[0].height + sc.arm.delta_z;
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.struck_while_stopped == 0);
  double t_rmpc = -1.0, t_past = -1.0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto& s = r.samples[k];
    if (t_rmpc < 0 && s.mode == Mode::kRmpc) t_rmpc = s.t;
    if (t_past < 0 && s.x[3] > 0.3) t_past = s.t;  // the arm's plane is past the crossing
    const auto pts = rmpc::model::arm_points<double>(sc.arm.links, s.x);
    const Eigen::Vector2d c = r.object(k, 0).position;
    const double d = rmpc::control::footprint_distance(pts, c).distance;
    // Wherever the links' footprint is over the object, L3 is above its top: the part over it
    // can only be L3, L1 and L2 being inside its edge.
    if (d < sc.objects[0].radius + sc.link_radius) {
      CHECK(pts.p3.z() > top);
      CHECK(pts.p4.z() > top);
    }
  }
  REQUIRE(t_rmpc >= 0.0);
  CHECK(t_rmpc < t_mid);  // the RMPC took over before the object reached the nominal path
  CHECK(t_past >= 0.0);   // and carried the transfer on past it
  CHECK(r.samples.back().mode == Mode::kNominal);
}

TEST_CASE("over a low cart the arm rises above it before it reaches the path, never under it") {
  auto sc = paper();
  // Crossing at 3 m, where pulling L2 in behind its edge would ask more of the arm than lifting
  // L3 over it (at 3.5 m the arm, still low from the pick, passes in front of it).
  const double t_mid = crossing_at_transfer(sc, 1.5, 0.3, 3.0);  // when it is on the nominal path
  const double top = sc.objects[0].height + sc.arm.delta_z;
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.struck_while_stopped == 0);
  double t_rise = -1.0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto& s = r.samples[k];
    if (t_rise < 0 && s.mode == Mode::kRmpc && s.p4.z() > top) t_rise = s.t;
    const auto pts = rmpc::model::arm_points<double>(sc.arm.links, s.x);
    const double d = rmpc::control::footprint_distance(pts, r.object(k, 0).position).distance;
    if (d < sc.objects[0].radius + sc.link_radius) {
      CHECK(pts.p3.z() > top);
      CHECK(pts.p4.z() > top);
    }
  }
  REQUIRE(t_rise >= 0.0);
  CHECK(t_rise < t_mid);  // up before the cart reached the nominal path
  CHECK(r.samples.back().mode == Mode::kNominal);
}

TEST_CASE("an object too tall to fly over: the arm retracts inside its edge") {
  auto sc = paper();
  const double t_mid = crossing_at_transfer(sc, 4.4, 0.6);
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.min_clearance > 0.0);
  // Around the crossing, the end effector is pulled in well inside the arc of radius 3.5 m.
  double r4_min = 1e9;
  for (const auto& s : r.samples)
    if (std::abs(s.t - t_mid) < 1.0) r4_min = std::min(r4_min, s.p4.head<2>().norm());
  CHECK(r4_min < 3.5 - 0.3);
  // It never rose over the object's top: the floor raising is only for what it can clear.
  for (const auto& s : r.samples) CHECK(s.p4.z() < 4.4 + 0.3);
}

TEST_CASE("step() allocates nothing outside Ipopt once the RMPC has solved, guard or none") {
  auto sc = paper();
  const double t_mid = crossing_at_transfer(sc, 2.8, 0.6);
  const rmpc::sim::Cylinder& object = sc.objects.front();
  for (const bool guarded : {false, true}) {
    CAPTURE(guarded);
    rmpc::control::RmpcSettings settings;
    settings.link_radius = sc.link_radius;
    if (guarded) settings.guard.emplace();
    rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                    RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
    rmpc::control::Measurement m = measuring(object, c.trajectory().x(0.0));
    rmpc::control::ObjectMeasurement& o = m.objects.front();
    // The Euler loop by hand (the simulator records, so it allocates), up to the crossing: the
    // first solves (cold, then warm) size Ipopt's and the controller's buffers.
    auto sample = [&](int k) {
      m.t = k * sc.arm.dt;
      o.position = object.p0 + object.v * m.t;
      const rmpc::control::Command cmd = c.step(m);
      m.x += sc.arm.dt * cmd.u;
      return cmd.solved;
    };
    int k = 0, solved = 0;
    while (solved < 3 && k * sc.arm.dt < t_mid + 5.0) solved += sample(k++) ? 1 : 0;
    REQUIRE(solved == 3);
    long allocations = 0;
    solved = 0;
    {
      const rmpc::testing::LimitMalloc guard({.max_allocations = -1, .ignore_ipopt = true});
      for (const int end = k + 20; k < end; ++k) solved += sample(k) ? 1 : 0;
      allocations = guard.allocations();
    }
    CHECK(solved > 0);
    CHECK(allocations == 0);
    // Without ignore_ipopt the counter sees the solves' own allocations: a fresh controller's
    // samples up to its first solve count more with them than without.
    const auto up_to_first_solve = [&](bool ignore_ipopt) {
      rmpc::control::RmpcController fresh(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                          RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
      rmpc::control::Measurement f = m;
      f.x = fresh.trajectory().x(0.0);
      const rmpc::testing::LimitMalloc count({.max_allocations = -1, .ignore_ipopt = ignore_ipopt});
      for (int j = 0; j * sc.arm.dt < t_mid + 5.0; ++j) {
        f.t = j * sc.arm.dt;
        f.objects.front().position = object.p0 + object.v * f.t;
        const rmpc::control::Command cmd = fresh.step(f);
        if (cmd.solved) break;
        f.x += sc.arm.dt * cmd.u;
      }
      return count.allocations();
    };
    CHECK(up_to_first_solve(false) > up_to_first_solve(true));
  }
}

TEST_CASE("lift limit and retract radius from the joint bounds, by hand") {
  const auto sc = paper();
  const rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                        RMPC_SOLVER_PACKAGE(default_arm_whole_n20_));
  // P3 highest with L1 upright (alpha = 0) and L2 as steep as beta allows (1.4 rad).
  CHECK(c.lift_limit() == Approx(2.5 + 2.0 * std::sin(1.4)));
  // Smallest disk about the base holding the arm: L2 as steep as it goes (beta = 1.4, 0.340 m
  // out), L3 hanging down from P3 (gamma = 0), L1 leaning back by half of that so that P2 and P3
  // are 0.170 m either side of the axis; the grid search finds it from above.
  CHECK(c.retract_radius() >= 0.5 * 2.0 * std::cos(1.4) - 1e-9);
  CHECK(c.retract_radius() <= 0.5 * 2.0 * std::cos(1.4) + 0.05);
}

TEST_CASE("no collision of a moving arm on seeded random traffic, for both controllers") {
  // The harder traffic, which also walks through the pick and the place.
  const auto base =
      rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/examples/scenarios/random-through-stations.toml");
  for (std::uint64_t seed : {1, 2, 3, 5}) {  // 5 turned into an object's sector once
    INFO("seed " << seed);
    const auto sc = rmpc::sim::reseeded(base, seed);
    const auto r = run_rmpc(sc);
    CHECK(r.summary.task_done);
    CHECK(r.summary.collisions == 0);
    CHECK(r.summary.struck_while_stopped == 0);
    CHECK(r.summary.min_clearance > 0.0);
    rmpc::control::SsmController ssm(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                     sc.ssm);
    const auto b = rmpc::sim::Simulator(sc).run(ssm);
    CHECK(b.summary.task_done);
    CHECK(b.summary.collisions == 0);  // it may be walked into while it stands still
  }
}

TEST_CASE("an object walking into the base region: no contact, stopping only if a command must") {
  // It stands 1.0 m from the base, inside the reach of the radius the arm retracts into. The
  // protective stop checks each command against its reach: the arm keeps clear without one. An
  // anticipation of 1 s stops the arm as it comes, as the rule of a fixed horizon did.
  const auto sc =
      rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/examples/scenarios/base-intrusion.toml");
  const auto r = run_rmpc(sc);
  CHECK(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.struck_while_stopped == 0);
  CHECK(r.summary.min_clearance > 0.0);

  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  settings.stop_horizon = 1.0;
  rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                  RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
  const auto early = rmpc::sim::Simulator(sc).run(c);
  CHECK(early.summary.time_stopped > 0.0);
  bool stopped = false;
  for (const auto& s : early.samples) stopped = stopped || s.mode == Mode::kStopped;
  CHECK(stopped);
  CHECK(early.summary.collisions == 0);
  CHECK(r.summary.completion_time <= early.summary.completion_time);
}

TEST_CASE("a rejoin at the end of the task goes straight to the final state at the rate bounds") {
  // Someone walks through the base region as the arm returns home from the last place: the arm
  // pulls in and stops while they pass, then rejoins. Its phase clock is at the task's end, so
  // the rejoin's target is the final state itself (not the lift's end, nearer in the joints),
  // and each joint closes its gap at its rate bound, then halves what is left per sample: done
  // within that time and a few samples, not after a tail a tracking gain of 2 /s leaves.
  auto sc = paper();
  rmpc::sim::Cylinder walker;
  walker.v = Eigen::Vector2d(0.6, 0.0);
  walker.p0 = Eigen::Vector2d(-4.0, -0.3);
  walker.t_start = 38.0 - 4.0 / 0.6;  // at the base at 38 s, the nominal task ending at 37.5 s
  walker.radius = 0.3;
  walker.height = 1.8;
  sc.objects = {walker};
  const auto r = run_rmpc(sc);
  REQUIRE(r.summary.task_done);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.prediction_misses == 0);
  CHECK(r.summary.stops_at_base >= 1);  // the situation: the arm stood while they passed
  // The last rejoin, and where it began.
  std::size_t first = r.samples.size();
  for (std::size_t i = r.samples.size(); i-- > 0;) {
    if (r.samples[i].mode == Mode::kRejoin) first = i;
    if (first < r.samples.size() && r.samples[i].mode != Mode::kRejoin &&
        r.samples[i].mode != Mode::kNominal)
      break;
  }
  REQUIRE(first < r.samples.size());
  const auto& from = r.samples[first];
  const rmpc::control::NominalTrajectory nominal(sc.arm, sc.task);
  const rmpc::model::Joints<double> gap = nominal.final_state() - from.x;
  const rmpc::model::Joints<double> lo = sc.arm.rate_bounds.lower(),
                                    hi = sc.arm.rate_bounds.upper();
  double least = 0.0;  // the least time the rate bounds allow (s)
  for (int i = 0; i < 4; ++i) least = std::max(least, gap[i] / (gap[i] > 0.0 ? hi[i] : lo[i]));
  REQUIRE(least > 0.3);  // a real gap: the arm pulled in from home's pose
  CHECK(r.summary.completion_time - from.t <= least + 5 * sc.arm.dt);
  // On the way the arm keeps to its rate bounds and never goes back out towards the place.
  for (std::size_t i = first; i < r.samples.size(); ++i) {
    CHECK((r.samples[i].u - hi).maxCoeff() <= 1e-9);
    CHECK((lo - r.samples[i].u).maxCoeff() <= 1e-9);
    CHECK(r.samples[i].p4.head<2>().norm() <= 1.5 + 0.05);
  }
}

TEST_CASE("an object coming in faster than the arm can retract: no infeasible problem posed") {
  // Its inner edge asks, stage by stage, for less than the arm can reach by then; the disks ask
  // no less than it can, and the stop and the sector rule cover the rest.
  const auto sc =
      rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/tests/data/base-walker-past-the-tucked-arm.toml");
  const auto r = run_rmpc(sc);
  CHECK(r.summary.task_done);
  CHECK(r.summary.stops_at_base >= 1);  // the situation: its disc reached the base region
  CHECK(r.summary.solves > 0);
  CHECK(r.summary.fallbacks_failed == 0);
  CHECK(r.summary.fallbacks == 0);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.prediction_misses == 0);
}

TEST_CASE("a solve over its budget falls back to the previous plan, then to a stop") {
  auto sc = paper();
  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  settings.budget = rmpc::control::SolveBudget::kWallClock;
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
    if (s.fallback) CHECK(s.cause == rmpc::control::FallbackCause::kOverTime);
  }
  CHECK(solved > 0);
  CHECK(fallback == solved);
  CHECK(c.fallbacks() == fallback);
  CHECK(r.summary.fallbacks == fallback);
  CHECK(r.summary.fallbacks_over_time == fallback);
}

TEST_CASE("a solve over its iteration budget falls back as one over its time budget does") {
  auto sc = paper();
  sc.max_time = 20.0;
  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  settings.solve_budget_iterations = 1;  // no solve of this problem converges in one iteration
  rmpc::control::RmpcController c(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                  RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
  const auto r = rmpc::sim::Simulator(sc).run(c);
  int solved = 0, fallback = 0;
  for (const auto& s : r.samples) {
    solved += s.solved;
    fallback += s.fallback;
    if (s.fallback) CHECK(s.u.isZero());
    if (s.fallback) CHECK(s.cause == rmpc::control::FallbackCause::kOverIterations);
    if (s.solved) CHECK(s.iterations <= 2);  // stopped at the first iteration past the budget
  }
  CHECK(solved > 0);
  CHECK(fallback == solved);
  CHECK(r.summary.fallbacks_over_iterations == fallback);
  CHECK(r.summary.fallbacks_over_time == 0);
}

TEST_CASE("background solves never change the command, and start the takeover warm") {
  auto sc = paper();
  const double t_mid = crossing_at_transfer(sc, 2.8, 0.6);
  const rmpc::sim::Cylinder& object = sc.objects.front();
  const auto controller = [&](bool background) {
    rmpc::control::RmpcSettings settings;
    settings.link_radius = sc.link_radius;
    settings.background_solves = background;
    return rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                         RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
  };
  rmpc::control::RmpcController with = controller(true), without = controller(false);
  // Both fed the same measurements, up to the takeover: the commands are the same to the bit,
  // and only one of them solved in the background.
  rmpc::control::Measurement m = measuring(object, with.trajectory().x(0.0));
  rmpc::control::ObjectMeasurement& o = m.objects.front();
  int background = 0, k = 0;
  rmpc::control::Command a, b;
  for (; k * sc.arm.dt < t_mid; ++k) {
    m.t = k * sc.arm.dt;
    o.position = object.p0 + object.v * m.t;
    a = with.step(m);
    b = without.step(m);
    CHECK_FALSE(b.background.solved);
    if (a.mode == Mode::kRmpc || b.mode == Mode::kRmpc) break;
    CHECK(a.mode == b.mode);
    CHECK(a.u == b.u);
    CHECK_FALSE(a.solved);
    if (a.background.solved) {
      ++background;
      CHECK(a.background.iterations > 0);
    }
    m.x += sc.arm.dt * a.u;
  }
  // Both take over at the same sample, one from the background's plan, the other cold.
  REQUIRE(a.mode == Mode::kRmpc);
  REQUIRE(b.mode == Mode::kRmpc);
  CHECK(background >= 1);
  CHECK_FALSE(a.background.solved);
  REQUIRE(a.solved);
  REQUIRE(b.solved);
  CAPTURE(a.iterations, b.iterations);
  CHECK(a.iterations < b.iterations);
  // And in the closed loop: the same collision-free run with them as without.
  const auto run = [&](bool background_solves) {
    rmpc::control::RmpcController c = controller(background_solves);
    return rmpc::sim::Simulator(sc).run(c);
  };
  const auto on = run(true), off = run(false);
  int solved_in_background = 0;
  for (const auto& s : on.samples) {
    solved_in_background += s.background.solved;
    if (s.background.solved) CHECK(s.mode != Mode::kRmpc);
  }
  for (const auto& s : off.samples) CHECK_FALSE(s.background.solved);
  CHECK(solved_in_background > 0);
  CHECK(on.summary.collisions == 0);
  CHECK(off.summary.collisions == 0);
  CHECK(on.summary.fallbacks == 0);
  CHECK(on.summary.task_done);
}

TEST_CASE("the default iteration budget keeps the paper's case free of fallbacks") {
  const auto sc = paper();
  const auto r = run_rmpc(sc);
  CHECK(r.summary.task_done);
  CHECK(r.summary.fallbacks == 0);
  CHECK(r.summary.iterations_max <= rmpc::control::kDefaultSolveBudgetIterations);
  // Twice over, the same figures: nothing in the loop depends on the clock.
  const auto again = run_rmpc(sc);
  CHECK(again.summary.completion_time == r.summary.completion_time);
  CHECK(again.summary.iterations_total == r.summary.iterations_total);
  CHECK(again.summary.min_clearance == r.summary.min_clearance);
}

namespace {

// The whole-arm package's symbols, its tables as given.
rmpc::solver::PackageSymbols whole_arm_symbols(const char* const* p_names, const int* w_blocks) {
  return {RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_whole_n20_, f),
          RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_whole_n20_, grad_f),
          RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_whole_n20_, g),
          RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_whole_n20_, jac_g),
          RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_whole_n20_, hess_l),
          RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_whole_n20_, w0),
          default_arm_whole_n20_lbw,
          default_arm_whole_n20_ubw,
          default_arm_whole_n20_lbg,
          default_arm_whole_n20_ubg,
          default_arm_whole_n20_dims,
          default_arm_whole_n20_w_block_names,
          w_blocks,
          default_arm_whole_n20_g_block_names,
          default_arm_whole_n20_g_blocks,
          p_names,
          default_arm_whole_n20_p_blocks};
}

}  // namespace

TEST_CASE("the controller finds its blocks by name and refuses a package without one, naming it") {
  const auto sc = paper();
  const rmpc::control::NominalTrajectory trajectory(sc.arm, sc.task);
  // The same package with its p block theta_hi under another name.
  std::vector<const char*> names(
      default_arm_whole_n20_p_block_names,
      default_arm_whole_n20_p_block_names + DEFAULT_ARM_WHOLE_N20_P_BLOCK_NAMES_SIZE);
  REQUIRE(std::string(names.back()) == "theta_hi");
  names.back() = "theta_max";
  const rmpc::solver::SolverPackage renamed(
      "renamed", whole_arm_symbols(names.data(), default_arm_whole_n20_w_blocks));
  CHECK_THROWS_WITH(rmpc::control::RmpcController(sc.arm, trajectory, renamed),
                    Catch::Contains("package 'renamed' is not a whole-arm-rmpc package") &&
                        Catch::Contains("no p block 'theta_hi'"));
  // And with u of 3 values a stage: the name is there, its shape is not.
  std::vector<int> w_blocks(default_arm_whole_n20_w_blocks,
                            default_arm_whole_n20_w_blocks + DEFAULT_ARM_WHOLE_N20_W_BLOCKS_SIZE);
  REQUIRE(std::string(default_arm_whole_n20_w_block_names[0]) == "u");
  w_blocks[2] = 3;
  const rmpc::solver::SolverPackage narrow(
      "narrow", whole_arm_symbols(default_arm_whole_n20_p_block_names, w_blocks.data()));
  CHECK_THROWS_WITH(rmpc::control::RmpcController(sc.arm, trajectory, narrow),
                    Catch::Contains("w block 'u' has 3 values per stage, not 4 per stage"));
  // The package as generated is taken.
  CHECK_NOTHROW(rmpc::control::RmpcController(
      sc.arm, trajectory,
      rmpc::solver::SolverPackage("whole", whole_arm_symbols(default_arm_whole_n20_p_block_names,
                                                             default_arm_whole_n20_w_blocks))));
}

TEST_CASE("a controller made for another problem is refused") {
  const auto sc = paper();
  CHECK_THROWS_WITH(
      rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                    RMPC_SOLVER_PACKAGE(default_arm_n20_)),
      Catch::Contains("package 'default_arm_n20_' is not a whole-arm-rmpc package") &&
          Catch::Contains("no p block 'R_in'"));
  rmpc::control::RmpcSettings bad;
  bad.solve_budget_ms = 0.0;
  CHECK_THROWS_WITH(
      rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                    RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), bad),
      Catch::Contains("budget"));
  rmpc::control::RmpcSettings no_iterations;
  no_iterations.solve_budget_iterations = 0;
  CHECK_THROWS_WITH(
      rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                    RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), no_iterations),
      Catch::Contains("budget"));
  // Every field is checked, and the message names it.
  const auto refused = [&](auto set, const char* field) {
    rmpc::control::RmpcSettings s;
    set(s);
    CAPTURE(field);
    CHECK_THROWS_WITH(
        rmpc::control::RmpcController(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                      RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), s),
        Catch::Contains(std::string("RmpcSettings::") + field));
  };
  using S = rmpc::control::RmpcSettings;
  const double nan = std::nan("");
  refused([](S& s) { s.link_radius = -0.1; }, "link_radius");
  refused([&](S& s) { s.margin = nan; }, "margin");
  refused([](S& s) { s.height_margin = -1.0; }, "height_margin");
  refused([](S& s) { s.lift_reserve = -1.0; }, "lift_reserve");
  refused([](S& s) { s.retract_speed = 0.0; }, "retract_speed");
  refused([](S& s) { s.clear_samples = 0; }, "clear_samples");
  refused([](S& s) { s.tracking_gain = 0.0; }, "tracking_gain");
  refused([](S& s) { s.rejoin_window = 0.0; }, "rejoin_window");
  refused([](S& s) { s.rejoin_speed = std::numeric_limits<double>::infinity(); }, "rejoin_speed");
  refused([](S& s) { s.stop_horizon = -1.0; }, "stop_horizon");
  refused([](S& s) { s.warm_start_age = -1; }, "warm_start_age");
  refused([&](S& s) { s.watch_distance = nan; }, "watch_distance");
  refused([](S& s) { s.rejoin_tolerance = 0.0; }, "rejoin_tolerance");
  refused([](S& s) { s.done_tolerance = 0.0; }, "done_tolerance");
  refused([](S& s) { s.inject_failure_every = -1; }, "inject_failure_every");
  refused([](S& s) { s.inject_slow_every = -1; }, "inject_slow_every");
  refused([](S& s) { s.budget = static_cast<rmpc::control::SolveBudget>(7); }, "budget");
  refused([](S& s) { s.linear_solver = static_cast<rmpc::control::LinearSolver>(7); },
          "linear_solver");
  CHECK(rmpc::control::RmpcSettings().problem().empty());
}

TEST_CASE("the whole-arm problem's slack lowers the raised floor, never the workspace's") {
  const auto pkg = RMPC_SOLVER_PACKAGE(default_arm_whole_n20_);
  std::vector<double> w(static_cast<std::size_t>(pkg.n_w()), 0.0);
  std::vector<double> p(static_cast<std::size_t>(pkg.n_p()), 0.0);
  const auto at = [](std::vector<double>& v, int i) -> double& {
    return v[static_cast<std::size_t>(i)];
  };
  const double z_min = paper().arm.z_min;
  for (int k = 0; k < pkg.horizon(); ++k) at(p, pkg.p_block("z_req").at(k)) = z_min;
  // x_1 with L1 tilted and L2 lowered: P3 at -0.58 m and P4 at -1.58 m, below z_min = 0.2 m;
  // eps_0 at its bound of 3 m.
  const double x1[4] = {-1.0, -1.3, 0.0, 0.0};
  for (int i = 0; i < 4; ++i) at(w, pkg.w_block("x").at(0, i)) = x1[i];
  at(w, pkg.w_block("eps").at(0)) = 3.0;
  std::vector<double> g(static_cast<std::size_t>(pkg.n_g()), 0.0);
  const double* args[2] = {w.data(), p.data()};
  double* res[1] = {g.data()};
  std::vector<double> work(static_cast<std::size_t>(pkg.max_work_size()));
  REQUIRE(pkg.g().eval(args, res, work.data()) == 0);
  for (int i = 0; i < 2; ++i) {
    const int floor = pkg.g_block("floor").at(0, i),
              ground = pkg.g_block("workspace_floor").at(0, i);
    CAPTURE(i);
    CHECK(at(g, floor) >= pkg.lbg()[floor]);         // the slack lifts the raised floor's row
    CHECK(at(g, ground) > pkg.ubg()[ground] + 0.5);  // and not the workspace's
  }
}
