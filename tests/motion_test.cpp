// The scenario's motion models (waypoints with corners and pauses, stochastic walkers, groups
// that split, reactive objects, carts) checked against hand-computed positions, the loader's
// refusal of motions beyond their declared bounds, and the simulator's count of prediction
// misses: zero for both controllers under straight walkers within the bounds.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "closed_loop.h"
#include "default_arm_whole_n20.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/config/config_error.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/robust_invariant_set.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/motion_paths.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/sensor_model.h"
#include "rmpc/sim/simulator.h"
#include "scenario_with_objects.h"

namespace {

using Catch::Matchers::Contains;
using Eigen::Vector2d;
using rmpc::sim::Cylinder;
using rmpc::sim::GroupFormation;
using rmpc::sim::MotionSegment;
using rmpc::sim::RunResult;
using rmpc::sim::Scenario;
using rmpc::sim::Waypoint;

const std::filesystem::path kScenarios =
    std::filesystem::path(RMPC_SOURCE_DIR) / "examples" / "scenarios";

Cylinder on_path(std::vector<MotionSegment> path) {
  Cylinder c;
  c.path = std::move(path);
  return c;
}

void require_at(const Cylinder& c, double t, Vector2d p) {
  INFO("t = " << t << ": " << c.position(t).transpose() << ", expected " << p.transpose());
  REQUIRE((c.position(t) - p).norm() < 1e-12);
}

// short.toml with its two straight objects replaced by `objects`.
Scenario short_with(std::string_view objects) {
  return rmpc_test::scenario_with_objects(kScenarios / "short.toml", objects, "short-motion.toml");
}

RunResult run(const std::string& controller, const Scenario& sc) {
  return rmpc_test::closed_loop(controller, sc);
}

}  // namespace

TEST_CASE("a corner: up to speed at a_max, cruise, brake to the corner, turn, go on") {
  const std::vector<Waypoint> w = {{{2.0, 0.0}, 1.0, 0.0}, {{2.0, 2.0}, 1.0, 0.0}};
  const Cylinder c = on_path(rmpc::sim::waypoint_path({0.0, 0.0}, 0.0, w, 1.0));
  // Leg 1: x = t^2 / 2 to 0.5 at 1 s, 1 m/s to 1.5 at 2 s, braking to 2 at 3 s.
  require_at(c, 0.5, {0.125, 0.0});
  require_at(c, 1.5, {1.0, 0.0});
  require_at(c, 2.5, {1.5 + 0.5 - 0.125, 0.0});
  require_at(c, 3.0, {2.0, 0.0});
  REQUIRE(c.velocity(3.0).norm() < 1e-12);
  REQUIRE((c.velocity(1.5) - Vector2d(1.0, 0.0)).norm() < 1e-12);
  // Leg 2 along +y from rest at 3 s, standing at the last waypoint from 6 s.
  require_at(c, 3.5, {2.0, 0.125});
  require_at(c, 6.0, {2.0, 2.0});
  require_at(c, 60.0, {2.0, 2.0});
  REQUIRE(rmpc::sim::path_top_speed(c.path, 60.0) == Approx(1.0));
  REQUIRE(rmpc::sim::path_top_acceleration(c.path) == Approx(1.0));
}

TEST_CASE("stop-and-go: a short leg peaks below its speed, then a pause at the waypoint") {
  const std::vector<Waypoint> w = {{{1.0, 0.0}, 2.0, 2.0}, {{2.0, 0.0}, 2.0, 0.0}};
  const Cylinder c = on_path(rmpc::sim::waypoint_path({0.0, 0.0}, 1.0, w, 1.0));
  // From t = 1: a 1 m leg at 1 m/s^2 peaks at 1 m/s at its middle (t = 2), stops at t = 3.
  require_at(c, 2.0, {0.5, 0.0});
  require_at(c, 3.0, {1.0, 0.0});
  require_at(c, 4.0, {1.0, 0.0});  // standing until t = 5
  require_at(c, 5.0, {1.0, 0.0});
  require_at(c, 6.0, {1.5, 0.0});
  require_at(c, 7.0, {2.0, 0.0});
  REQUIRE(c.velocity(4.5).norm() == 0.0);
  REQUIRE(c.velocity(6.0).x() == Approx(1.0));
}

TEST_CASE("a group side by side splits: each member turns at a_max and walks on") {
  Cylinder leader;
  leader.id = 3;
  leader.top_speed = 1.0;
  leader.top_acceleration = 1.0;
  const std::vector<Waypoint> w = {{{10.0, 0.0}, 1.0, 0.0}};
  GroupFormation f;
  f.members = 2;
  f.spacing = 1.0;
  f.split_time = 3.0;
  f.split_angle = std::numbers::pi / 2.0;
  const auto g = rmpc::sim::group_members(leader, w, f);
  REQUIRE(g.size() == 2);
  REQUIRE(g[0].id == 3);
  REQUIRE(g[1].id == 4);
  // Together until 3 s: 0.5 m in the first second, then 1 m/s; y = -0.5 and +0.5.
  require_at(g[0], 2.0, {1.5, -0.5});
  require_at(g[1], 3.0, {2.5, 0.5});
  // Member 1 turns +90 degrees: dv = (-1, 1) over sqrt(2) s at 1 m/s^2, then walks +y.
  const double r2 = std::sqrt(2.0);
  const Vector2d turned(2.5 + r2 - 1.0 / r2, 0.5 + 1.0 / r2);
  require_at(g[1], 3.0 + r2, turned);
  require_at(g[1], 4.0 + r2, turned + Vector2d(0.0, 1.0));
  require_at(g[0], 4.0 + r2, Vector2d(turned.x(), -turned.y()) - Vector2d(0.0, 1.0));
  REQUIRE(rmpc::sim::path_top_acceleration(g[1].path) == Approx(1.0));
  REQUIRE(rmpc::sim::path_top_speed(g[1].path, 100.0) == Approx(1.0));
}

TEST_CASE("a group in file: each member walks the leader's path later") {
  Cylinder leader;
  leader.top_speed = 1.0;
  leader.top_acceleration = 1.0;
  const std::vector<Waypoint> w = {{{10.0, 0.0}, 0.5, 0.0}};
  GroupFormation f;
  f.members = 3;
  f.in_file = true;
  f.spacing = 1.0;  // 2 s apart at 0.5 m/s
  const auto g = rmpc::sim::group_members(leader, w, f);
  REQUIRE(g[2].t_start == 4.0);
  for (double t : {0.3, 1.0, 5.0, 12.0}) require_at(g[2], t + 4.0, g[0].position(t));
}

TEST_CASE("an approaching object speeds up at a_max, walks at its top speed, stops at distance") {
  Cylinder c;
  c.p0 = {5.0, 0.0};
  c.radius = 0.5;
  c.top_speed = 1.0;
  c.top_acceleration = 1.0;
  c.reaction.kind = rmpc::sim::ReactionKind::kApproach;
  c.reaction.distance = 1.0;
  c.path = {MotionSegment{0.0, c.p0, Vector2d::Zero(), Vector2d::Zero()}};
  // An arm standing upright: its footprint is the base.
  const rmpc::model::ArmPoints<double> upright{{0.0, 0.0, 1.0}, {0.0, 0.0, 2.0}, {0.0, 0.0, 3.0}};
  const double dt = 0.1;
  for (int k = 0; k < 100; ++k) rmpc::sim::step_reaction(c, k * dt, dt, upright);
  // At a_max from rest up to the top speed at 1 s: x = 5 - t^2 / 2.
  for (int k = 1; k <= 10; ++k) {
    const double x = 5.0 - 0.5 * (k * dt) * (k * dt);
    INFO(k);
    REQUIRE(c.position(k * dt).x() == Approx(x).epsilon(1e-12));
    REQUIRE(c.position(k * dt).y() == 0.0);
  }
  REQUIRE(c.velocity(1.05).x() == Approx(-1.0));
  REQUIRE(rmpc::sim::path_top_acceleration(c.path) <= 1.0 + 1e-12);
  // It stops with its edge about 1 m from the base, never closer.
  const double x_end = c.position(10.0).x();
  REQUIRE(x_end >= 1.5 - 1e-9);
  REQUIRE(x_end < 1.6);
  REQUIRE(c.velocity(10.0).norm() < 1e-3);
  // Its velocity changed by at most a_max dt per sample.
  for (std::size_t j = 1; j < c.path.size(); ++j)
    REQUIRE((c.path[j].v - c.path[j - 1].v).norm() <= 0.1 + 1e-12);
}

TEST_CASE("an object keeping its distance turns away from the arm") {
  Cylinder c;
  c.p0 = {5.0, 0.0};
  c.radius = 0.5;
  c.top_speed = 1.5;
  c.top_acceleration = 2.0;
  c.reaction.kind = rmpc::sim::ReactionKind::kKeepAway;
  c.reaction.distance = 2.0;
  c.reaction.walk = {-1.0, 0.0};
  c.path = {MotionSegment{0.0, c.p0, c.reaction.walk, Vector2d::Zero()}};
  const rmpc::model::ArmPoints<double> upright{{0.0, 0.0, 1.0}, {0.0, 0.0, 2.0}, {0.0, 0.0, 3.0}};
  double closest = 5.0;
  for (int k = 0; k < 100; ++k) {
    rmpc::sim::step_reaction(c, k * 0.1, 0.1, upright);
    closest = std::min(closest, c.position(k * 0.1).x());
  }
  // Walking in at 1 m/s until its edge is 2 m off (x = 2.5), then turning at 2 m/s^2: 0.25 m
  // further before it stands (a sample more at most), then hovering about the distance.
  REQUIRE(closest > 2.5 - 0.25 - 0.1);
  REQUIRE(closest < 2.5);
  REQUIRE(std::abs(c.position(10.0).x() - 2.5) < 0.5);
  for (std::size_t j = 1; j < c.path.size(); ++j)
    REQUIRE((c.path[j].v - c.path[j - 1].v).norm() <= 0.2 + 1e-12);
}

TEST_CASE("the scenario keys: each model loads, and paths beyond the declared bounds are refused") {
  const Scenario s = short_with(R"(
[[objects]]
position = [6.0, 0.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
model = "waypoints"
top_speed = 1.2
top_acceleration = 1.0
waypoints = [{ point = [4.0, 0.0], speed = 1.0, pause = 2.0 }, { point = [4.0, 5.0], speed = 1.2, pause = 0.0 }]

[[objects]]
position = [-6.0, 0.0]
radius = 0.3
height = 1.8
start = 1.0
end = inf
[objects.motion]
model = "group"
top_speed = 1.0
top_acceleration = 1.0
waypoints = [{ point = [-6.0, 6.0], speed = 1.0, pause = 0.0 }]
members = 3
formation = "side"
spacing = 0.8
split_time = 5.0
split_angle = 0.5
)");
  REQUIRE(s.objects.size() == 4);
  REQUIRE(s.objects[3].id == 3);
  const Cylinder& w = s.objects[0];
  REQUIRE(w.speed_bound() == 1.2);
  REQUIRE(w.acceleration_bound() == 1.0);
  // 2 m at 1 m/s with 1 m/s^2 ramps: at the waypoint at t = 3, standing until 5.
  require_at(w, 4.0, {4.0, 0.0});

  const auto refused = [](std::string_view motion, std::string_view message) {
    const std::string text = std::string(R"(
[[objects]]
position = [6.0, 0.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
)") + std::string(motion);
    REQUIRE_THROWS_WITH(short_with(text), Contains(std::string(message)));
  };
  refused(R"(model = "waypoints"
top_speed = 1.0
top_acceleration = 1.0
waypoints = [{ point = [4.0, 0.0], speed = 1.5, pause = 0.0 }])",
          "short-motion.toml:60: objects[0].motion.waypoints[0].speed: speed 1.5 m/s is above "
          "the motion's top_speed 1 m/s");
  refused(R"(model = "walker"
top_speed = 1.0
top_acceleration = 0.0
mean_velocity = [-0.5, 0.0]
reversion = 0.5
wander = 0.5
step = 0.5)",
          "top_acceleration: 0 is outside the plausible range (0, 50] m/s^2");
  refused(R"(model = "approach"
top_speed = 1.0
top_acceleration = 1.0
velocity = [-2.0, 0.0]
distance = 1.0)",
          "objects[0].motion.velocity: speed 2 m/s is above the motion's top_speed 1 m/s");
  refused(R"(model = "teleport"
top_speed = 1.0
top_acceleration = 1.0)",
          "'teleport' is not a motion model");
}

TEST_CASE("a stochastic walker keeps its bounds, and its path is the seed's") {
  const std::string walker = R"(
[[objects]]
position = [6.0, -6.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
model = "walker"
top_speed = 1.2
top_acceleration = 1.5
mean_velocity = [-0.6, 0.6]
reversion = 0.5
wander = 3.0
step = 0.2
)";
  const Scenario s = short_with(walker);
  const Cylinder& c = s.objects[0];
  REQUIRE(rmpc::sim::path_top_speed(c.path, s.max_time) <= 1.2 + 1e-9);
  REQUIRE(rmpc::sim::path_top_acceleration(c.path) <= 1.5 + 1e-9);
  REQUIRE(rmpc::sim::path_top_acceleration(c.path) > 1.0);  // it does wander
  const Scenario same = short_with(walker);
  REQUIRE(same.objects[0].position(30.0) == c.position(30.0));
  const Scenario other = rmpc::sim::reseeded(s, 7);
  REQUIRE(other.objects[0].position(30.0) != c.position(30.0));
  REQUIRE(rmpc::sim::reseeded(s, s.random.seed).objects[0].position(30.0) == c.position(30.0));
}

TEST_CASE("straight walkers within the bounds: no prediction misses, for both controllers") {
  const Scenario sc = rmpc::sim::load_scenario(kScenarios / "short.toml");
  for (const std::string controller : {"rmpc", "ssm"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    REQUIRE(r.summary.predictions_checked > 100);
    REQUIRE(r.summary.prediction_misses == 0);
  }
}

TEST_CASE("a stop-turn: missed by constant velocity, held by the acceleration bound") {
  // A 1 m/s stop-turn toward the arm: delta_v = 0.3 m/s alone does not cover it.
  const Scenario sc = short_with(R"(
[[objects]]
position = [6.0, 2.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
model = "waypoints"
top_speed = 1.0
top_acceleration = 2.0
waypoints = [{ point = [4.0, 2.0], speed = 1.0, pause = 1.0 }, { point = [4.0, -4.0], speed = 1.0, pause = 0.0 }]
)");
  REQUIRE(rmpc::sim::acceleration_bound(sc) == 2.0);
  for (const std::string controller : {"rmpc", "ssm"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    REQUIRE(r.summary.predictions_checked > 100);
    CHECK(r.summary.prediction_misses == 0);
    CHECK(r.summary.collisions == 0);
  }
  // The paper's constant-velocity prediction (a_max = 0, the same path declared straight) misses
  // it.
  Scenario paper = sc;
  paper.objects[0].top_acceleration = 0.0;
  REQUIRE(run("rmpc", paper).summary.prediction_misses > 0);
}

TEST_CASE("reactive objects within their bounds: no prediction misses, replayed exactly") {
  const Scenario sc = short_with(R"(
[[objects]]
position = [6.0, 1.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
model = "approach"
top_speed = 0.8
top_acceleration = 1.0
velocity = [-0.5, 0.0]
distance = 1.2

[[objects]]
position = [-6.0, 1.0]
radius = 0.3
height = 1.8
start = 2.0
end = inf
[objects.motion]
model = "keep_away"
top_speed = 1.0
top_acceleration = 1.0
velocity = [0.6, 0.0]
distance = 1.5
)");
  for (const std::string controller : {"rmpc", "ssm"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    REQUIRE(r.summary.predictions_checked > 100);
    CHECK(r.summary.prediction_misses == 0);
    // The recorded states are those of the object's path (what the validator rebuilds).
    const Cylinder& c = sc.objects[0];
    REQUIRE(r.object(0, 0).position == c.p0);
  }
}

TEST_CASE("Z's warning time: the acceleration bound shortens it; a_max = 0 is the paper's") {
  const auto arm = rmpc::config::load_arm_config(std::filesystem::path(RMPC_SOURCE_DIR) /
                                                 "examples" / "arms" / "default-arm.toml");
  rmpc::control::RobustInvariantSetParameters z;
  z.object_speed = 1.2;
  z.object_radius = 0.3;
  const double path = z.detection_radius - arm.r_arm - z.object_radius;
  const double speed = z.object_speed + arm.delta_v;
  REQUIRE(rmpc::control::RobustInvariantSet(arm, z).warning_time() == path / speed);
  z.object_acceleration = 1.0;
  const double t = rmpc::control::RobustInvariantSet(arm, z).warning_time();
  REQUIRE(speed * t + 0.5 * t * t == Approx(path));
  REQUIRE(t < path / speed);
}

TEST_CASE("each object's prediction grows with its own acceleration bound, not the scenario's") {
  // A straight walker (a_max = 0) beside a stochastic walker (a_max = 1 m/s^2).
  const Scenario sc = short_with(R"(
[[objects]]
position = [1.383, 4.973]
velocity = [0.205, -0.564]
radius = 0.3
height = 2.8
start = 0.0
end = inf

[[objects]]
position = [5.0, -3.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
model = "walker"
top_speed = 1.0
top_acceleration = 1.0
mean_velocity = [-0.5, 0.0]
reversion = 0.5
wander = 0.5
step = 0.5
)");
  rmpc::sim::SensorModel sensor(sc);
  rmpc::control::Measurement m;
  sensor.measure(1.0, sc.x0, sc.objects, m);
  REQUIRE(m.objects.size() == 2);
  const double delta_v = sc.arm.delta_v, dt = sc.arm.dt;
  const auto expected = [&](int id, double ahead) {
    const double a = id == 0 ? 0.0 : 1.0;
    return delta_v * ahead + 0.5 * a * ahead * ahead;
  };
  const auto age = [&](int id) { return m.objects[static_cast<std::size_t>(id)].age; };
  REQUIRE(m.objects[0].acceleration == 0.0);
  REQUIRE(m.objects[1].acceleration == 1.0);
  const auto check = [&](const rmpc::control::Command& cmd) {
    int discs[2] = {0, 0};
    for (const rmpc::control::PredictedDisc& d : cmd.predictions) {
      INFO("object " << d.id << " stage " << d.stage);
      REQUIRE((d.id == 0 || d.id == 1));
      ++discs[d.id];
      CHECK(d.radius == Approx(expected(d.id, age(d.id) + d.stage * dt)).margin(1e-12));
    }
    REQUIRE(discs[0] > 0);
    REQUIRE(discs[0] == discs[1]);
  };
  rmpc::control::RmpcController rmpc(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                     RMPC_SOLVER_PACKAGE(default_arm_whole_n20_),
                                     rmpc::sim::rmpc_settings(sc));
  check(rmpc.step(m));
  rmpc::control::SsmController ssm(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                   rmpc::sim::ssm_parameters(sc), {}, sc.guard);
  check(ssm.step(m));
  // Z keeps the worst object's bound: the scenario's largest.
  REQUIRE(rmpc::sim::acceleration_bound(sc) == 1.0);
}
