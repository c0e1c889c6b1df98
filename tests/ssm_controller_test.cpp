// SsmController: the three regions of eq. (30), the repulsive term of eq. (29), the prediction
// of the objects, closed loops on the Euler model, and no allocation in step().
#include "rmpc/control/ssm_controller.h"

#include <catch2/catch.hpp>

#include "control_fixtures.h"
#include "limit_malloc.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/command.h"
#include "rmpc/control/measurement.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/pick_and_place_task.h"
#include "rmpc/control/ssm_parameters.h"
#include "rmpc/model/arm_kinematics.h"

using rmpc::control::Command;
using rmpc::control::Measurement;
using rmpc::control::Mode;
using rmpc::control::NominalTrajectory;
using rmpc::control::ObjectMeasurement;
using rmpc::control::PickAndPlaceTask;
using rmpc::control::SsmController;
using rmpc::control::SsmParameters;
using rmpc::testing::default_arm;
using rmpc::testing::test_task;
using Joints = rmpc::model::Joints<double>;

namespace {

PickAndPlaceTask test_task(int cycles = 2) {
  PickAndPlaceTask t;
  t.home = {3.5, 0.0, 1.5};
  t.pick = {0.0, 3.6, 0.5};
  t.place = {2.5, -2.5, 0.5};
  t.approach_height = 1.0;
  t.dwell = 0.5;
  t.cycles = cycles;
  return t;
}

SsmController make_controller(int cycles = 2) {
  return SsmController(default_arm(), NominalTrajectory(default_arm(), test_task(cycles)),
                       SsmParameters{});
}

// An object of radius 0.3 m whose axis is `offset` from the end effector (horizontally).
ObjectMeasurement object_at(const Joints& x, const Eigen::Vector2d& offset) {
  ObjectMeasurement o;
  o.id = 1;
  o.position = rmpc::model::end_effector(default_arm().links, x).head<2>() + offset;
  o.radius = 0.3;
  o.height = 2.0;
  return o;
}

Measurement measure(const Joints& x, double t = 0.0) {
  Measurement m;
  m.t = t;
  m.x = x;
  return m;
}

bool within_rate_bounds(const Joints& u) {
  const auto& r = default_arm().rate_bounds;
  return (u.array() >= r.lower().array() - 1e-12).all() &&
         (u.array() <= r.upper().array() + 1e-12).all();
}

}  // namespace

TEST_CASE("safe region: nominal speed along the trajectory", "[ssm]") {
  SsmController c = make_controller();
  const auto& tr = c.trajectory();
  const double dt = default_arm().dt;
  Measurement m = measure(tr.x(0.0));
  Command cmd = c.step(m);  // no object at all
  CHECK(cmd.mode == Mode::kNominal);
  CHECK(c.phase_time() == Approx(dt));
  CHECK((cmd.u - tr.u(0.0)).norm() < 1e-12);
  CHECK(std::isinf(c.distance()));

  m.x = tr.x(dt);
  m.objects.push_back(object_at(m.x, {0.0, 10.0}));  // d = 9.7 m > R2
  cmd = c.step(m);
  CHECK(cmd.mode == Mode::kNominal);
  CHECK(c.phase_time() == Approx(2.0 * dt));
  CHECK((cmd.u - tr.u(dt)).norm() < 1e-12);
  CHECK(c.distance() == Approx(9.7));
  CHECK(std::string(c.name()) == "ssm");
  CHECK(std::string(rmpc::control::mode_name(cmd.mode)) == "nominal");
}

TEST_CASE("active region: reduced speed and a push away from the object", "[ssm]") {
  const double dt = default_arm().dt, k = SsmParameters{}.repulsive_gain;
  for (const double side : {1.0, -1.0}) {
    CAPTURE(side);
    SsmController c = make_controller();
    const auto& tr = c.trajectory();
    Measurement m = measure(tr.x(0.0));
    m.objects.push_back(object_at(m.x, {0.0, side * 2.3}));  // d = 2.0 m in [R3, R2]
    const Command cmd = c.step(m);
    CHECK(cmd.mode == Mode::kSlowed);
    CHECK(std::string(rmpc::control::mode_name(cmd.mode)) == "slowed");
    CHECK(c.phase_time() == Approx(0.4 * dt));
    CHECK(c.distance() == Approx(2.0));
    // Home faces +x (theta = 0) at rho = 3.5 m: the push k / d^2 along -+y turns the base by
    // -+ k / d^2 / rho; the other joints follow the slowed trajectory.
    const Joints slowed = 0.4 * tr.u(0.0);
    CHECK(cmd.u.head<3>().isApprox(slowed.head<3>()));
    const double push = cmd.u[3] - slowed[3];
    CHECK(push == Approx(-side * k / 4.0 / 3.5));
    // Turning by it moves the end effector away from the object.
    const auto& L = default_arm().links;
    const Eigen::Vector2d ph = m.objects[0].position;
    Joints turned = m.x;
    turned[3] += dt * push;
    const double before = (rmpc::model::end_effector(L, m.x).head<2>() - ph).norm();
    const double after = (rmpc::model::end_effector(L, turned).head<2>() - ph).norm();
    CHECK(after > before);
    CHECK(within_rate_bounds(cmd.u));
  }
}

TEST_CASE("critical region: stop with the phase clock frozen", "[ssm]") {
  SsmController c = make_controller();
  const auto& tr = c.trajectory();
  Measurement m = measure(tr.x(0.0));
  c.step(m);
  const double s = c.phase_time();
  m.x = tr.x(s);
  m.objects.push_back(object_at(m.x, {1.5, 0.0}));  // d = 1.2 m < R3
  for (int i = 0; i < 5; ++i) {
    const Command cmd = c.step(m);
    CHECK(cmd.mode == Mode::kStopped);
    CHECK(cmd.u == Joints::Zero());
    CHECK(c.phase_time() == s);
  }
  // The nearest object decides: a far one as well changes nothing.
  m.objects.push_back(object_at(m.x, {0.0, 20.0}));
  CHECK(c.step(m).mode == Mode::kStopped);
  // Gone: on again at full speed.
  m.objects.clear();
  CHECK(c.step(m).mode == Mode::kNominal);
  CHECK(c.phase_time() == Approx(s + default_arm().dt));
}

TEST_CASE("objects are predicted to now and measured to their surface", "[ssm]") {
  // Each measurement on its own (the paper's prediction): a tracker would keep the first,
  // newer frame over the second, older one.
  SsmParameters untracked;
  untracked.track_objects = false;
  SsmController c(default_arm(), NominalTrajectory(default_arm(), test_task(2)), untracked);
  const Joints x = c.trajectory().x(0.0);
  Measurement m = measure(x);
  ObjectMeasurement o = object_at(x, {0.0, 5.3});
  o.velocity = {0.0, -2.0};
  m.objects.push_back(o);  // measured 5.0 m from the surface: safe
  CHECK(c.step(m).mode == Mode::kNominal);
  m.objects[0].age = 1.5;  // but 1.5 s old: now 2.0 m away
  m.x = c.trajectory().x(c.phase_time());
  m.objects[0].position = object_at(m.x, {0.0, 5.3}).position;
  CHECK(c.step(m).mode == Mode::kSlowed);
  CHECK(c.distance() == Approx(2.0));
  m.objects[0].radius = 1.0;  // a wider object: 1.3 m from its surface
  CHECK(c.step(m).mode == Mode::kStopped);
}

TEST_CASE("closed loop on the Euler model: the task is done on time without objects", "[ssm]") {
  SsmController c = make_controller();
  const auto& tr = c.trajectory();
  const double dt = default_arm().dt;
  Joints x = tr.start_state();
  int steps = 0, first_cycle_done_at = -1;
  while (!c.task_done() && steps < 2000) {
    const Command cmd = c.step(measure(x, steps * dt));
    REQUIRE(within_rate_bounds(cmd.u));
    x = rmpc::model::euler_step(x, cmd.u, dt);
    if (c.cycles_done() == 1 && first_cycle_done_at < 0) first_cycle_done_at = steps;
    ++steps;
  }
  REQUIRE(c.task_done());
  CHECK(c.cycles_done() == 2);
  // One command per sample of the trajectory, and one more sample to see the arm at home.
  CHECK(steps == tr.sample_count());
  CHECK(first_cycle_done_at * dt == Approx(tr.cycle_duration() - dt));
  CHECK((x - tr.final_state()).norm() < 1e-9);
  CHECK(c.step(measure(x)).u == Joints::Zero());
}

TEST_CASE("closed loop: a passing object slows the arm, which rejoins and finishes later",
          "[ssm]") {
  const auto& arm = default_arm();
  SsmController c = make_controller(1);
  const auto& tr = c.trajectory();
  const double dt = arm.dt;
  Joints x = tr.start_state();
  int steps = 0, slowed = 0, stopped = 0;
  double max_error = 0.0;
  while (!c.task_done() && steps < 3000) {
    const double t = steps * dt;
    Measurement m = measure(x, t);
    // A person walking by along x = 1 m from t = 2 s to 12 s, passing the pick at (0, 3.6).
    if (t >= 2.0 && t < 12.0) {
      ObjectMeasurement o;
      o.position = {1.0, -4.0 + 0.8 * (t - 2.0)};
      o.velocity = {0.0, 0.8};
      o.radius = 0.3;
      m.objects.push_back(o);
    }
    const Command cmd = c.step(m);
    REQUIRE(within_rate_bounds(cmd.u));
    slowed += cmd.mode == Mode::kSlowed;
    stopped += cmd.mode == Mode::kStopped;
    if (cmd.mode == Mode::kStopped) CHECK(cmd.u == Joints::Zero());
    x = rmpc::model::euler_step(x, cmd.u, dt);
    max_error = std::max(max_error, (x - tr.x(c.phase_time())).lpNorm<Eigen::Infinity>());
    ++steps;
  }
  REQUIRE(c.task_done());
  CHECK(c.cycles_done() == 1);
  CHECK(slowed > 0);
  CHECK(stopped > 0);
  CHECK(steps > tr.sample_count());
  CHECK(max_error < 0.2);  // pushed off by the repulsion, pulled back by the tracking term
  CHECK((x - tr.final_state()).lpNorm<Eigen::Infinity>() <= 0.01);
}

TEST_CASE("step() does not allocate", "[ssm]") {
  SsmController c = make_controller();
  Measurement m = measure(c.trajectory().x(0.0));
  m.objects.push_back(object_at(m.x, {0.0, 2.3}));
  m.objects.push_back(object_at(m.x, {0.0, -9.0}));
  double sum = 0.0;
  long allocations = 0;
  {
    const rmpc::testing::LimitMalloc guard;
    for (int i = 0; i < 100; ++i) sum += c.step(m).u.sum();
    allocations = guard.allocations();
  }
  CHECK(allocations == 0);
  CHECK(std::isfinite(sum));
}

TEST_CASE("parameters out of range are refused", "[ssm]") {
  const auto& arm = default_arm();
  const NominalTrajectory tr(arm, test_task(1));
  SsmParameters p;
  p.r3 = 3.5;  // > r2
  CHECK_THROWS_AS(SsmController(arm, tr, p), std::invalid_argument);
  p = SsmParameters{};
  p.slow_factor = 0.0;
  CHECK_THROWS_AS(SsmController(arm, tr, p), std::invalid_argument);
  CHECK(std::string(rmpc::control::mode_name(Mode::kStopped)) == "stopped");
  CHECK(std::string(rmpc::control::mode_name(Mode::kRmpc)) == "rmpc");
  CHECK(std::string(rmpc::control::mode_name(Mode::kRejoin)) == "rejoin");
}
