#include "rmpc/sim/scenario.h"

#include <catch2/catch.hpp>

#include "extreme_numbers.h"
#include "replace_line.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>

#include "rmpc/config/config_error.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/arm_clearance.h"
#include "rmpc/sim/simulator.h"
#include "scratch_dir.h"

using rmpc::config::ConfigError;
using rmpc::sim::Cylinder;
using rmpc::sim::load_scenario;
using rmpc::sim::parse_scenario;
using rmpc::sim::Scenario;

namespace {

const std::filesystem::path kSource(RMPC_SOURCE_DIR);
const std::filesystem::path kScenarios = kSource / "examples" / "scenarios";

// A valid scenario, with line numbers known to the tests below; its arm path is relative to
// examples/scenarios.
constexpr std::string_view kValid = R"(name = "test"
arm = "../arms/default-arm.toml"

[task]
home = [1.5, 0.0, 3.0]
pick = [0.608, -3.447, 0.5]
place = [0.608, 3.447, 0.5]
approach_height = 1.0
dwell = 0.5
cycles = 3

[detection]
radius = 8.0

[random]
seed = 3
count = 2
start = [0.0, 10.0]
height = [2.0, 4.0]
speed = [0.5, 1.0]
radius = [0.2, 0.4]
miss_distance = [3.0, 4.0]
station_clearance = 0.5

[sensor]
seed = 9
delay_min = 0.05
delay_max = 0.15
error_scale = 1.0

[safety]
link_radius = 0.1

[ssm]
r2 = 3.0
r3 = 1.5
slow_factor = 0.4
repulsive_gain = 0.5

[simulation]
max_time = 60.0
substeps = 10

[[objects]]
position = [5.0, -2.0]
velocity = [-0.5, 0.5]
radius = 0.3
height = 2.8
start = 0.0
end = inf

[[objects]]
position = [4.0, 4.0]
velocity = [0.0, -1.0]
radius = 0.25
height = 3.5
start = 2.0
end = 20.0
)";

// kValid with line `line` (1-based) replaced by `text` (which may hold several lines, or none).
std::string with_line(int line, std::string_view text) {
  return rmpc::testing::replace_line(kValid, line, text);
}

Scenario parse(const std::string& text) {
  return parse_scenario(text, "s.toml", kScenarios);
}

// Parses `text` as "bad.toml" and checks the ConfigError names the file, the line and the key.
void check_error(const std::string& text, int line, const std::string& key,
                 const std::string& message_part) {
  INFO(text);
  try {
    (void)parse_scenario(text, "bad.toml", kScenarios);
    FAIL("no ConfigError");
  } catch (const ConfigError& err) {
    const std::string what = err.what();
    INFO(what);
    CHECK(err.file() == "bad.toml");
    CHECK(err.line() == line);
    CHECK(err.key() == key);
    const std::string location = "bad.toml:" + std::to_string(line) + ": ";
    CHECK(what.rfind(key.empty() ? location : location + key + ": ", 0) == 0);
    CHECK(what.find(message_part) != std::string::npos);
  }
}

// The smallest horizontal distance from q to an object's path inside the detection circle.
double path_distance(const Cylinder& c, const Eigen::Vector2d& q) {
  const Eigen::Vector2d a = c.p0, b = c.position(c.t_end);
  const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - q).norm();
}

// The smallest distance from the base to the line an object walks.
double miss_distance(const Cylinder& c) {
  const Eigen::Vector2d u = c.v.normalized();
  return std::abs(c.p0.x() * u.y() - c.p0.y() * u.x());
}

}  // namespace

TEST_CASE("the inline scenario is read completely") {
  const Scenario s = parse(std::string(kValid));
  CHECK(s.name == "test");
  CHECK(s.arm_file == (kSource / "examples" / "arms" / "default-arm.toml").lexically_normal());
  CHECK(s.arm.name == "default-arm");
  CHECK(s.task.home == Eigen::Vector3d(1.5, 0.0, 3.0));
  CHECK(s.task.pick == Eigen::Vector3d(0.608, -3.447, 0.5));
  CHECK(s.task.approach_height == 1.0);
  CHECK(s.task.dwell == 0.5);
  CHECK(s.task.cycles == 3);
  CHECK(s.detection_radius == 8.0);
  CHECK(s.random.seed == 3);
  CHECK(s.random.start_max == 10.0);
  CHECK(s.random.miss_min == 3.0);
  CHECK(s.sensor.seed == 9);
  CHECK(s.sensor.delay_min == 0.05);
  CHECK(s.sensor.delay_max == 0.15);
  CHECK(s.sensor.error_scale == 1.0);
  CHECK(s.link_radius == 0.1);
  CHECK(s.ssm.r2 == 3.0);
  CHECK(s.ssm.r3 == 1.5);
  CHECK(s.ssm.slow_factor == 0.4);
  CHECK(s.ssm.repulsive_gain == 0.5);
  CHECK(s.max_time == 60.0);
  CHECK(s.substeps == 10);

  // Listed objects first (ids 0, 1), then the drawn ones (2, 3).
  REQUIRE(s.objects.size() == 4);
  for (int i = 0; i < 4; ++i) CHECK(s.objects[static_cast<std::size_t>(i)].id == i);
  CHECK(s.objects[0].p0 == Eigen::Vector2d(5.0, -2.0));
  CHECK(s.objects[0].v == Eigen::Vector2d(-0.5, 0.5));
  CHECK(s.objects[0].radius == 0.3);
  CHECK(s.objects[0].height == 2.8);
  CHECK(std::isinf(s.objects[0].t_end));
  CHECK(s.objects[1].t_start == 2.0);
  CHECK(s.objects[1].t_end == 20.0);

  // x0 is the nominal trajectory's start, with P4 at home.
  const rmpc::control::NominalTrajectory nominal(s.arm, s.task);
  CHECK(s.x0 == nominal.start_state());
  CHECK((rmpc::model::end_effector(s.arm.links, s.x0) - s.task.home).norm() < 1e-9);
}

TEST_CASE(
    "drawn objects start on the detection circle, cross it at their miss distance and are "
    "the same for a seed") {
  const Scenario a = parse(with_line(17, "count = 50"));
  const Scenario b = parse(with_line(17, "count = 50"));
  REQUIRE(a.objects.size() == 52);
  bool sides[2] = {false, false};
  for (std::size_t i = 2; i < a.objects.size(); ++i) {
    const Cylinder& c = a.objects[i];
    INFO("object " << i);
    CHECK(c.p0.norm() == Approx(8.0));
    CHECK(c.t_start >= 0.0);
    CHECK(c.t_start <= 10.0);
    CHECK(c.height >= 2.0);
    CHECK(c.height <= 4.0);
    CHECK(c.v.norm() >= 0.5);
    CHECK(c.v.norm() <= 1.0);
    CHECK(c.radius >= 0.2);
    CHECK(c.radius <= 0.4);
    CHECK(miss_distance(c) >= 3.0 - 1e-9);
    CHECK(miss_distance(c) <= 4.0 + 1e-9);
    // Its edge keeps station_clearance (0.5 m) from the pick and the place.
    CHECK(path_distance(c, a.task.pick.head<2>()) - c.radius >= 0.5 - 1e-9);
    CHECK(path_distance(c, a.task.place.head<2>()) - c.radius >= 0.5 - 1e-9);
    CHECK(c.p0.dot(c.v) < 0.0);                                     // heading inwards
    CHECK(c.position(c.t_end).norm() == Approx(8.0).margin(1e-9));  // leaves on the far side
    sides[(c.p0.x() * c.v.y() - c.p0.y() * c.v.x()) > 0.0 ? 1 : 0] = true;
    CHECK(c.p0 == b.objects[i].p0);
    CHECK(c.v == b.objects[i].v);
    CHECK(c.height == b.objects[i].height);
  }
  CHECK(sides[0]);
  CHECK(sides[1]);
  CHECK(parse(with_line(16, "seed = 4")).objects[2].p0 != a.objects[2].p0);
}

TEST_CASE("the example scenarios load") {
  const Scenario paper = load_scenario(kScenarios / "paper.toml");
  CHECK(paper.name == "paper");
  CHECK(paper.arm.name == "default-arm");
  CHECK(paper.task.cycles == 3);
  REQUIRE(paper.objects.size() == 4);
  const double heights[] = {2.8, 3.3, 3.7, 4.4};
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(paper.objects[i].height == heights[i]);
    CHECK(paper.objects[i].t_start == 0.0);
    CHECK(paper.objects[i].radius == 0.3);
    CHECK(paper.objects[i].v.norm() == Approx(0.3).margin(1e-3));  // slow walkers
  }

  const Scenario random = load_scenario(kScenarios / "random.toml");
  CHECK(random.name == "random");
  CHECK(random.objects.size() == 8);
  CHECK(random.random.count == 8);
  CHECK(random.random.station_clearance == 1.0);
  const Scenario through = load_scenario(kScenarios / "random-through-stations.toml");
  CHECK(through.random.station_clearance == 0.0);
  CHECK(through.objects.size() == 8);

  const Scenario intrusion = load_scenario(kScenarios / "base-intrusion.toml");
  CHECK(intrusion.name == "base-intrusion");
  const Scenario short_run = load_scenario(kScenarios / "short.toml");
  const Scenario faults = load_scenario(kScenarios / "faults.toml");
  CHECK(faults.faults.any);
  CHECK(faults.guard);
  CHECK(faults.faults.plant.actuator == rmpc::model::ActuatorModel::kFirstOrderLag);
  for (const Scenario* s : {&paper, &random, &through, &intrusion, &short_run, &faults}) {
    INFO(s->name);
    CHECK(s->warnings.empty());
  }
  REQUIRE(intrusion.objects.size() == 2);
  CHECK(miss_distance(intrusion.objects[0]) < 1e-12);  // straight at the base
  CHECK(
      (intrusion.objects[0].position(intrusion.objects[0].t_end) - intrusion.objects[1].p0).norm() <
      1e-12);
}

TEST_CASE(
    "paper.toml: the objects cross the end effector's arc, stay out of the base region and "
    "never touch the arm resting at a waypoint") {
  const Scenario s = load_scenario(kScenarios / "paper.toml");
  const rmpc::control::NominalTrajectory nominal(s.arm, s.task);
  const auto& w = nominal.waypoints();
  const rmpc::sim::ArmClearance arm(s.arm.links, s.link_radius);
  const double arc = std::hypot(s.task.pick.x(), s.task.pick.y());
  const double pick_angle = std::atan2(s.task.pick.y(), s.task.pick.x());
  const double place_angle = std::atan2(s.task.place.y(), s.task.place.x());
  for (const Cylinder& c : s.objects) {
    INFO("object " << c.id);
    CHECK(miss_distance(c) > 2.5);
    bool crosses = false;
    double clearance = std::numeric_limits<double>::infinity();
    for (double t = 0.0; t < 60.0; t += 0.05) {  // objects move <= 0.04 m a step
      const Eigen::Vector2d p = c.position(t);
      const double angle = std::atan2(p.y(), p.x());
      crosses =
          crosses || (std::abs(p.norm() - arc) < 0.05 && angle > pick_angle && angle < place_angle);
      for (const auto* x : {&w.home, &w.above_pick, &w.pick, &w.above_place, &w.place})
        clearance = std::min(clearance, arm.clearance(*x, c, t));
    }
    CHECK(crosses);
    CHECK(clearance > 0.5);
  }
}

TEST_CASE("a scenario file that cannot be read") {
  const auto missing = kScenarios / "none.toml";
  try {
    (void)load_scenario(missing);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.file() == missing.string());
    CHECK(e.line() == 0);
    CHECK(std::string(e.what()).find("cannot open") != std::string::npos);
  }
}

TEST_CASE("TOML syntax errors carry the line") {
  check_error(with_line(9, "dwell = = 0.5"), 9, "", "TOML syntax error");
}

TEST_CASE("a missing key or table is reported at the line of its table") {
  check_error(with_line(1, ""), 1, "name", "missing key");
  check_error(with_line(9, ""), 4, "task.dwell", "missing key");
  check_error(with_line(22, ""), 15, "random.miss_distance", "missing key");
  check_error(with_line(42, ""), 40, "simulation.substeps", "missing key");
  check_error(with_line(49, ""), 44, "objects[0].start", "missing key");
  check_error(with_line(58, ""), 52, "objects[1].end", "missing key");
  check_error(with_line(31, "[safety_margin]"), 31, "safety_margin", "unknown key");
  std::string no_ssm(kValid);
  no_ssm.erase(no_ssm.find("[ssm]"), no_ssm.find("[simulation]") - no_ssm.find("[ssm]"));
  check_error(no_ssm, 1, "ssm", "missing table");
  std::string no_objects(kValid);
  no_objects.erase(no_objects.find("[[objects]]"));
  check_error(no_objects, 1, "objects", "missing array of tables");
}

TEST_CASE("an unknown key is named, at its own line") {
  check_error(with_line(9, "dwell = 0.5\nspeed = 2.0"), 10, "task.speed", "unknown key");
  check_error(with_line(2, "arm = \"../arms/default-arm.toml\"\nseed = 1"), 3, "seed",
              "unknown key");
  check_error(with_line(50, "end = inf\ncolour = \"red\""), 51, "objects[0].colour", "unknown key");
}

TEST_CASE("a value of the wrong type is named") {
  check_error(with_line(10, "cycles = \"three\""), 10, "task.cycles", "expected an integer");
  check_error(with_line(42, "substeps = 2.5"), 42, "simulation.substeps",
              "expected an integer, got the floating-point number 2.5");
  check_error(with_line(5, "home = [1.5, 0.0]"), 5, "task.home", "expected an array of 3");
  check_error(with_line(2, "arm = 3"), 2, "arm", "expected a string");
  check_error(with_line(45, "position = [5.0, \"x\"]"), 45, "objects[0].position[1]",
              "expected a number");
  check_error(with_line(13, "radius = [8.0]"), 13, "detection.radius", "expected a number");
  check_error(with_line(19, "height = 3.0"), 19, "random.height", "expected an array of 2");
  check_error(with_line(50, "end = -inf"), 50, "objects[0].end", "not a finite number");
}

TEST_CASE("bad ranges and values") {
  check_error(with_line(19, "height = [4.0, 2.0]"), 19, "random.height", "min 4 is above max 2");
  check_error(with_line(20, "speed = [0.0, 1.0]"), 20, "random.speed", "not positive");
  check_error(with_line(18, "start = [-1.0, 10.0]"), 18, "random.start", "negative");
  check_error(with_line(22, "miss_distance = [3.0, 9.0]"), 22, "random.miss_distance",
              "not below the detection radius");
  check_error(with_line(23, "station_clearance = -0.5"), 23, "random.station_clearance",
              "negative");
  check_error(with_line(23, "station_clearance = 6.0"), 23, "random.station_clearance",
              "no path in the miss_distance range keeps 6 m from the pick and the place");
  check_error(with_line(17, "count = -1"), 17, "random.count",
              "-1 is outside the allowed range [0, 10000]");
  check_error(with_line(16, "seed = -3"), 16, "random.seed", "negative");
  check_error(with_line(28, "delay_max = 0.01"), 28, "sensor.delay_max", "below delay_min");
  check_error(with_line(27, "delay_min = -0.1"), 27, "sensor.delay_min", "negative");
  check_error(with_line(29, "error_scale = 1.5"), 29, "sensor.error_scale",
              "outside the plausible range [0, 1]");
  check_error(with_line(32, "link_radius = 0"), 32, "safety.link_radius", "not positive");
  check_error(with_line(36, "r3 = 3.0"), 36, "ssm.r3", "not below r2");
  check_error(with_line(37, "slow_factor = 1.5"), 37, "ssm.slow_factor",
              "outside the plausible range [0, 1]");
  check_error(with_line(38, "repulsive_gain = -1"), 38, "ssm.repulsive_gain", "negative");
  check_error(with_line(41, "max_time = 0.05"), 41, "simulation.max_time", "shorter than one");
  check_error(with_line(42, "substeps = 0"), 42, "simulation.substeps",
              "0 is outside the allowed range [1, 1000]");
  check_error(with_line(13, "radius = 4.0"), 13, "detection.radius", "does not enclose");
  check_error(with_line(10, "cycles = 0"), 10, "task.cycles",
              "0 is outside the allowed range [1, 10000]");
  check_error(with_line(9, "dwell = -0.5"), 9, "task.dwell", "negative");
  check_error(with_line(8, "approach_height = 0"), 8, "task.approach_height", "not positive");
  check_error(with_line(8, "approach_height = 5.7"), 8, "task.approach_height", "ceiling");
  check_error(with_line(47, "radius = -0.3"), 47, "objects[0].radius", "not positive");
  check_error(with_line(56, "height = 0"), 56, "objects[1].height", "not positive");
  check_error(with_line(58, "end = 2.0"), 58, "objects[1].end", "not after start");
  check_error(with_line(57, "start = -1"), 57, "objects[1].start", "negative");
}

TEST_CASE("task points out of the arm's reach") {
  check_error(with_line(6, "pick = [5.5, 0.0, 0.5]"), 6, "task.pick", "beyond the reach radius");
  check_error(with_line(7, "place = [0.6, 3.4, 0.1]"), 7, "task.place", "outside the workspace");
  check_error(with_line(5, "home = [4.8, 0.0, 3.0]"), 5, "task.home", "cannot be reached");
  check_error(with_line(8, "approach_height = 3.5"), 8, "task.approach_height",
              "above the pick cannot be reached");
}

TEST_CASE("a bad arm path is reported at the arm key") {
  check_error(with_line(2, "arm = \"../arms/none.toml\""), 2, "arm", "does not exist");
  check_error(with_line(2, "arm = \"../arms\""), 2, "arm", "is not a regular file");
  check_error(with_line(2, "arm = \"\""), 2, "arm", "must not be empty");
}

TEST_CASE("errors in the arm file name the arm file") {
  const auto dir = rmpc_test::scratch_dir("scenario_test", "arm");
  std::ifstream in(kSource / "examples" / "arms" / "default-arm.toml");
  std::stringstream arm;
  arm << in.rdbuf();
  std::string text = arm.str();
  text.replace(text.find("horizon = 20"), 12, "horizon = 0");
  const auto bad_arm = dir / "bad-arm.toml";
  std::ofstream(bad_arm) << text;
  try {
    (void)parse_scenario(with_line(2, "arm = \"bad-arm.toml\""), "s.toml", dir);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.file() == bad_arm.string());
    CHECK(e.key() == "controller.horizon");
    CHECK(e.line() > 0);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("every number of a scenario has a plausible range, given in the message") {
  const std::string outside = "is outside the plausible range ";
  check_error(with_line(5, "home = [1e300, 0.0, 3.0]"), 5, "task.home[0]",
              "x = 1e+300 " + outside + "[-1000, 1000] m");
  check_error(with_line(8, "approach_height = 1e300"), 8, "task.approach_height",
              outside + "(0, 100] m");
  check_error(with_line(9, "dwell = 1e300"), 9, "task.dwell", outside + "[0, 86400] s");
  check_error(with_line(13, "radius = 1e300"), 13, "detection.radius", outside + "(0, 100] m");
  check_error(with_line(18, "start = [0.0, 1e300]"), 18, "random.start[1]",
              "max = 1e+300 " + outside + "[0, 86400] s");
  check_error(with_line(19, "height = [2.0, 1e300]"), 19, "random.height[1]",
              outside + "(0, 100] m");
  check_error(with_line(20, "speed = [0.25, 1e300]"), 20, "random.speed[1]",
              "max = 1e+300 " + outside + "[0, 20] m/s");
  check_error(with_line(21, "radius = [0.2, 1e300]"), 21, "random.radius[1]",
              outside + "(0, 100] m");
  check_error(with_line(23, "station_clearance = 1e300"), 23, "random.station_clearance",
              outside + "[0, 100] m");
  check_error(with_line(27, "delay_min = 1e300"), 27, "sensor.delay_min", outside + "[0, 86400] s");
  check_error(with_line(28, "delay_max = 1e300"), 28, "sensor.delay_max", outside + "[0, 86400] s");
  check_error(with_line(32, "link_radius = 1e300"), 32, "safety.link_radius",
              "1e+300 " + outside + "(0, 100] m");
  check_error(with_line(35, "r2 = 1e300"), 35, "ssm.r2", outside + "(0, 100] m");
  check_error(with_line(38, "repulsive_gain = 1e300"), 38, "ssm.repulsive_gain",
              outside + "[0, 1000000]");
  check_error(with_line(41, "max_time = 1e300"), 41, "simulation.max_time",
              outside + "[0, 86400] s");
  check_error(with_line(41, "max_time = 1e6"), 41, "simulation.max_time", outside + "[0, 86400] s");
  check_error(with_line(45, "position = [1e300, 0.0]"), 45, "objects[0].position[0]",
              outside + "[-1000, 1000] m");
  check_error(with_line(46, "velocity = [1e300, 0]"), 46, "objects[0].velocity[0]",
              "vx = 1e+300 " + outside + "[-20, 20] m/s");
  check_error(with_line(47, "radius = 1e300"), 47, "objects[0].radius", outside + "(0, 100] m");
  check_error(with_line(48, "height = 1e300"), 48, "objects[0].height", outside + "(0, 100] m");
  check_error(with_line(49, "start = 1e300"), 49, "objects[0].start", outside + "[0, 86400] s");
  check_error(with_line(58, "end = 1e300"), 58, "objects[1].end", outside + "[0, 86400] s");
  // end = inf stays "never leaves".
  CHECK(std::isinf(parse(std::string(kValid)).objects[0].t_end));
}

TEST_CASE("an object's speed is within the speed limit") {
  check_error(with_line(46, "velocity = [15.0, 15.0]"), 46, "objects[0].velocity",
              "speed 21.2132 m/s is above the limit of 20 m/s");
  CHECK(parse(with_line(46, "velocity = [12.0, 16.0]")).objects[0].v.norm() == Approx(20.0));
}

TEST_CASE("counts that would size an allocation are located errors, not std::bad_alloc") {
  check_error(with_line(17, "count = 1000000000"), 17, "random.count",
              "outside the allowed range [0, 10000]");
  check_error(with_line(17, "count = 9999"), 17, "random.count",
              "2 listed objects and 9999 drawn ones are 10001, more than the limit of 10000");
  check_error(with_line(10, "cycles = 1000000000"), 10, "task.cycles",
              "outside the allowed range [1, 10000]");
  check_error(with_line(10, "cycles = 2147483648"), 10, "task.cycles",
              "outside the allowed range [1, 10000]");
  check_error(with_line(42, "substeps = 100000000"), 42, "simulation.substeps",
              "outside the allowed range [1, 1000]");
  // Cycles within their range whose nominal trajectory is longer than any run may be.
  check_error(with_line(10, "cycles = 10000"), 4, "task", "samples");
  check_error(with_line(9, "dwell = 86400"), 4, "task", "samples");
}

TEST_CASE("the work of a run is bounded before it starts") {
  // 864,000 samples at 0.1 s, each with 1,000 clearance sub-steps.
  check_error(rmpc::testing::replace_line(with_line(41, "max_time = 86400"), 42, "substeps = 1000"),
              41, "simulation.max_time",
              "864000 samples (max_time / sample_time) times 1000 substeps");
  // The states of all objects at every sample are recorded.
  check_error(rmpc::testing::replace_line(with_line(41, "max_time = 86400"), 17, "count = 10"), 41,
              "simulation.max_time", "864000 samples of 12 objects");
  // Within the limits: a day at 0.1 s with 10 sub-steps and the two listed objects.
  const Scenario day =
      parse(rmpc::testing::replace_line(with_line(41, "max_time = 86400"), 17, "count = 0"));
  CHECK(day.max_time == 86400.0);
  CHECK(rmpc::sim::max_samples(day) == 864000);
}

TEST_CASE("drawn traffic that could not be seen is an error at its key, never silently none") {
  // At 20 m/s, a path 7.99 m from the base is inside the 8 m detection circle for 0.04 s, less
  // than one sample.
  check_error(rmpc::testing::replace_line(with_line(20, "speed = [0.5, 20.0]"), 22,
                                          "miss_distance = [3.0, 7.99]"),
              20, "random.speed", "less than one sample time");
  // Every drawn object would start after the run has ended.
  check_error(with_line(18, "start = [61.0, 70.0]"), 18, "random.start",
              "no drawn object starts before max_time = 60 s");
  // Without drawn objects the [random] ranges are not used.
  CHECK(parse(rmpc::testing::replace_line(with_line(18, "start = [61.0, 70.0]"), 17, "count = 0"))
            .objects.size() == 2);
}

TEST_CASE("a delay at or beyond the horizon's length is a warning that says what it means") {
  CHECK(parse(std::string(kValid)).warnings.empty());
  const Scenario s = parse(with_line(28, "delay_max = 2.0"));  // N dt = 20 * 0.1 s
  REQUIRE(s.warnings.size() == 1);
  const std::string& w = s.warnings[0];
  INFO(w);
  CHECK(w.rfind("s.toml:28: warning: sensor.delay_max: ", 0) == 0);
  CHECK(w.find("2 s is at or beyond the horizon's length N * dt = 20 * 0.1 = 2 s") !=
        std::string::npos);
  CHECK(parse(with_line(28, "delay_max = 1.99")).warnings.empty());
}

TEST_CASE("a string with an embedded NUL is refused, not cut") {
  check_error(with_line(2, "arm = \"../arms/default-arm.toml\\u0000.bak\""), 2, "arm", "NUL");
  check_error(with_line(1, "name = \"te\\u0000st\""), 1, "name", "NUL");
}

TEST_CASE("a sample time that would make a run too long is refused at the run's length") {
  const auto dir = rmpc_test::scratch_dir("scenario_test", "dt");
  std::ifstream in(kSource / "examples" / "arms" / "default-arm.toml");
  std::stringstream arm;
  arm << in.rdbuf();
  std::string text = arm.str();
  text.replace(text.find("sample_time = 0.1"), 17, "sample_time = 0.001");
  std::ofstream(dir / "fast-arm.toml") << text;
  const std::string scenario = rmpc::testing::replace_line(
      rmpc::testing::replace_line(with_line(2, "arm = \"fast-arm.toml\""), 42, "substeps = 1"), 41,
      "max_time = 2000");
  try {
    (void)parse_scenario(scenario, "s.toml", dir);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.key() == "simulation.max_time");
    CHECK(e.line() == 41);
    CHECK(std::string(e.what()).find("2000000 samples (max_time / sample_time), more than the "
                                     "limit of 1000000") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("valid but probably unmeant values are warnings, located") {
  // The nominal trajectory of three cycles is longer than 10 s.
  const Scenario short_run = parse(with_line(41, "max_time = 10.0"));
  REQUIRE(short_run.warnings.size() == 1);
  CHECK(short_run.warnings[0].rfind("s.toml:41: warning: simulation.max_time: 10 s is shorter "
                                    "than the task's nominal trajectory",
                                    0) == 0);
  // A listed object that starts after the run has ended.
  const Scenario late =
      parse(rmpc::testing::replace_line(with_line(57, "start = 60.0"), 58, "end = 70.0"));
  REQUIRE(late.warnings.size() == 1);
  CHECK(late.warnings[0].rfind("s.toml:57: warning: objects[1].start: 60 s is at or after "
                               "max_time = 60 s: the object never appears in the run",
                               0) == 0);
}

TEST_CASE("too many listed objects are refused at the objects key") {
  std::string text = std::string(kValid).substr(0, std::string(kValid).find("[[objects]]"));
  text = rmpc::testing::replace_line(text, 17, "count = 0");
  text.insert(text.find("[task]"), "objects = [\n");
  std::string objects;
  for (int i = 0; i <= 10000; ++i)
    objects +=
        "{position = [5, 0], velocity = [0, 0], radius = 0.1, height = 1, start = 0, end = 1},\n";
  text.insert(text.find("[task]"), objects + "]\n");
  check_error(text, 4, "objects", "10001 listed objects, more than the limit of 10000");
}

TEST_CASE("the simulator refuses a scenario built in code beyond the work limits") {
  Scenario s = parse(std::string(kValid));
  s.max_time = 1e7;
  rmpc::control::SsmController ssm(s.arm, rmpc::control::NominalTrajectory(s.arm, s.task), s.ssm);
  CHECK_THROWS_WITH(rmpc::sim::Simulator(s).run(ssm),
                    Catch::Contains("100000000 samples (max_time / sample_time), more than the "
                                    "limit of 1000000 per run"));
  for (const double absurd : {1e300, std::numeric_limits<double>::quiet_NaN()}) {
    s.max_time = absurd;
    CHECK_THROWS_WITH(rmpc::sim::Simulator(s).run(ssm),
                      Catch::Contains("more than the limit of 1000000 per run"));
  }
  // Objects added in code count as well.
  s.max_time = 60.0;
  s.objects.resize(70000, s.objects[0]);
  CHECK_THROWS_WITH(rmpc::sim::Simulator(s).run(ssm),
                    Catch::Contains("600 samples of 70000 objects are 42000000 recorded object "
                                    "states, more than the limit of 4000000"));
}

TEST_CASE("any number replaced by an extreme value is read or refused with a ConfigError") {
  // Every other outcome (std::bad_alloc, std::invalid_argument from deeper down, a hang) is a
  // value whose range or cross-check is missing.
  const int tried = rmpc::testing::for_each_extreme_number(
      std::string(kValid), [](const std::string& text, int line, const std::string& mutated) {
        INFO("line " << line << ": " << mutated);
        try {
          (void)parse_scenario(text, "m.toml", kScenarios);
        } catch (const ConfigError&) {
        }
      });
  CHECK(tried > 300);
}

namespace {

// The optional tables, after kValid's objects; every fault key with a value that is valid.
constexpr std::string_view kFaultTables = R"(
[faults]
error_factor = 1.5
position_noise = 0.05
speed_factor = 2.0

[faults.dropout]
rate = 0.01
samples = 20
object = -1
times = [5.0, 12.5]

[faults.missed]
rate = 0.02

[faults.invalid]
rate = 0.03

[faults.frozen]
rate = 0.04
samples = 6

[faults.outlier]
rate = 0.05
distance = 4.0

[faults.late]
rate = 0.06
extra = 0.8

[faults.solver]
fail_every = 3
slow_every = 5

[faults.plant]
actuator = "second-order"
omega = 12.0
zeta = 0.7
accel_max = 6.0
joint_noise = 0.002

[guard]
max_speed = 2.5
max_age = 0.6
predict_limit = 1.2
position_tolerance = 0.15

[solver]
budget = "wall-clock"
iterations = 120
milliseconds = 60.0

[prediction]
objects = "measured"

[monitor]
object_speed = 1.8
lag = 0.05
margin = 0.2
position_tolerance = 0.12
)";

std::string with_faults() {
  return std::string(kValid) + std::string(kFaultTables);
}

// with_faults() with the line `old` (whole, unique) replaced by `text`; line: its number.
std::string with_fault_line(std::string_view old, std::string_view text, int& line) {
  std::string s = with_faults();
  const std::size_t at = s.find("\n" + std::string(old) + "\n");
  REQUIRE(at != std::string::npos);
  line =
      static_cast<int>(std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
      2;
  s.replace(at + 1, old.size(), text);
  return s;
}

// offset: the error's line after the replaced one (an added key on the next line).
void check_fault_error(std::string_view old, std::string_view text, const std::string& key,
                       const std::string& message_part, int offset = 0) {
  int line = 0;
  const std::string s = with_fault_line(old, text, line);
  check_error(s, line + offset, key, message_part);
}

}  // namespace

TEST_CASE("without [faults], [guard], [solver] and [monitor] the scenario has none of them") {
  const Scenario s = parse(std::string(kValid));
  CHECK(s.track_objects);  // without [prediction], each object is predicted from its track
  CHECK_FALSE(s.faults.any);
  CHECK_FALSE(s.guard);
  CHECK_FALSE(s.monitor);
  CHECK(s.solve.budget == rmpc::control::SolveBudget::kIterations);
  CHECK(s.solve.iterations == rmpc::control::kDefaultSolveBudgetIterations);
  CHECK(s.faults.error_factor == 1.0);
  CHECK(s.faults.speed_factor == 1.0);
  CHECK(s.faults.plant.actuator == rmpc::model::ActuatorModel::kZeroOrderHold);
}

TEST_CASE("every fault, the guard, the solve budget and the monitor are read") {
  const Scenario s = parse(with_faults());
  const auto& f = s.faults;
  CHECK(f.any);
  CHECK(f.error_factor == 1.5);
  CHECK(f.position_noise == 0.05);
  CHECK(f.speed_factor == 2.0);
  CHECK(f.dropout.rate == 0.01);
  CHECK(f.dropout.samples == 20);
  CHECK(f.dropout.object == -1);
  CHECK(f.dropout.times == std::vector<double>{5.0, 12.5});
  CHECK(f.missed_rate == 0.02);
  CHECK(f.invalid_rate == 0.03);
  CHECK(f.frozen.rate == 0.04);
  CHECK(f.frozen.samples == 6);
  CHECK(f.outlier.rate == 0.05);
  CHECK(f.outlier.distance == 4.0);
  CHECK(f.late.rate == 0.06);
  CHECK(f.late.extra == 0.8);
  CHECK(f.solver.fail_every == 3);
  CHECK(f.solver.slow_every == 5);
  CHECK(f.plant.actuator == rmpc::model::ActuatorModel::kSecondOrder);
  CHECK(f.plant.parameters.omega == 12.0);
  CHECK(f.plant.parameters.zeta == 0.7);
  CHECK(f.plant.parameters.accel_max == 6.0);
  CHECK(f.plant.joint_noise == 0.002);
  REQUIRE(s.guard);
  CHECK(s.guard->max_speed == 2.5);
  CHECK(s.guard->max_age == 0.6);
  CHECK(s.guard->predict_limit == 1.2);
  CHECK(s.guard->position_tolerance == 0.15);
  CHECK(s.guard->detection_radius == s.detection_radius);
  CHECK(s.solve.budget == rmpc::control::SolveBudget::kWallClock);
  CHECK(s.solve.iterations == 120);
  CHECK(s.solve.milliseconds == 60.0);
  CHECK_FALSE(s.track_objects);  // [prediction] objects = "measured"
  REQUIRE(s.monitor);
  CHECK(s.monitor->object_speed == 1.8);
  CHECK(s.monitor->lag == 0.05);
  CHECK(s.monitor->margin == 0.2);
  CHECK(s.monitor->position_tolerance == 0.12);
  CHECK(s.warnings.empty());

  const Scenario lag = parse(std::string(kValid) +
                             "\n[faults.plant]\nactuator = \"lag\"\ntau = 0.1\njoint_noise = 0\n");
  CHECK(lag.faults.plant.actuator == rmpc::model::ActuatorModel::kFirstOrderLag);
  CHECK(lag.faults.plant.parameters.tau == 0.1);
}

TEST_CASE("faults without a guard are a warning that says what it means") {
  const Scenario s = parse(std::string(kValid) + "\n[faults.missed]\nrate = 0.1\n");
  REQUIRE(s.warnings.size() == 1);
  CHECK_THAT(s.warnings[0], Catch::Contains("no [guard]: the controllers take every measurement"));
}

TEST_CASE("each fault key: a bad value is a located error with its range") {
  const std::string outside = "is outside the plausible range ";
  check_fault_error("error_factor = 1.5", "error_factor = 1000", "faults.error_factor",
                    outside + "[0, 100]");
  check_fault_error("position_noise = 0.05", "position_noise = -1", "faults.position_noise",
                    outside + "[0, 100] m");
  check_fault_error("speed_factor = 2.0", "speed_factor = 0.5", "faults.speed_factor",
                    outside + "[1, 10]");
  check_fault_error("speed_factor = 2.0", "speed_factor = 11", "faults.speed_factor",
                    outside + "[1, 10]");
  {  // an object 3 m/s fast, 8 times as fast: beyond any plausible speed
    int line = 0;
    const std::string text = with_fault_line("speed_factor = 2.0", "speed_factor = 8.0", line);
    const std::size_t at = text.find("velocity = [0.0, -1.0]");
    REQUIRE(at != std::string::npos);
    check_error(std::string(text).replace(at, 22, "velocity = [0.0, -3.0]"), line,
                "faults.speed_factor",
                "8 makes the scenario's fastest object (3 m/s) move at 24 m/s, above the limit "
                "of 20 m/s");
  }
  check_fault_error("rate = 0.01", "rate = 1.5", "faults.dropout.rate", outside + "[0, 1]");
  check_fault_error("samples = 20", "samples = 0", "faults.dropout.samples",
                    "0 is outside the allowed range [1, 1000000]");
  check_fault_error("object = -1", "object = 7", "faults.dropout.object",
                    "object 7 is not one of the scenario's 4 objects");
  check_fault_error("object = -1", "object = -2", "faults.dropout.object",
                    "-2 is outside the allowed range [-1, 9999]");
  check_fault_error("times = [5.0, 12.5]", "times = [5.0, -1]", "faults.dropout.times[1]",
                    outside + "[0, 86400] s");
  check_fault_error("times = [5.0, 12.5]", "times = 5.0", "faults.dropout.times",
                    "expected an array of times");
  check_fault_error("rate = 0.02", "rate = nan", "faults.missed.rate", "not a finite number");
  check_fault_error("rate = 0.03", "rate = -0.1", "faults.invalid.rate", outside + "[0, 1]");
  check_fault_error("rate = 0.04", "rate = 2", "faults.frozen.rate", outside + "[0, 1]");
  check_fault_error("samples = 6", "samples = 2.5", "faults.frozen.samples", "expected an integer");
  check_fault_error("rate = 0.05", "rate = 1e300", "faults.outlier.rate", outside + "[0, 1]");
  check_fault_error("distance = 4.0", "distance = 0", "faults.outlier.distance", "not positive");
  check_fault_error("rate = 0.06", "rate = -1", "faults.late.rate", outside + "[0, 1]");
  check_fault_error("extra = 0.8", "extra = 1e6", "faults.late.extra", outside + "[0, 86400] s");
  check_fault_error("fail_every = 3", "fail_every = -3", "faults.solver.fail_every",
                    "-3 is outside the allowed range [0, 1000000]");
  check_fault_error("slow_every = 5", "slow_every = \"5\"", "faults.solver.slow_every",
                    "expected an integer");
  check_fault_error("actuator = \"second-order\"", "actuator = \"cvode\"", "faults.plant.actuator",
                    "'cvode' is not an actuator model");
  check_fault_error("omega = 12.0", "omega = 0", "faults.plant.omega",
                    outside + "[0.1, 1000] rad/s");
  check_fault_error("zeta = 0.7", "zeta = 100", "faults.plant.zeta", outside + "[0.01, 10]");
  check_fault_error("accel_max = 6.0", "accel_max = 0", "faults.plant.accel_max",
                    outside + "[0.01, 10000] rad/s^2");
  check_fault_error("accel_max = 6.0", "accel_max = 6.0\ntau = 0.1", "faults.plant.tau",
                    "unknown key", 1);
  check_fault_error("joint_noise = 0.002", "joint_noise = 2", "faults.plant.joint_noise",
                    outside + "[0, 1] rad");
  check_fault_error("max_speed = 2.5", "max_speed = 0", "guard.max_speed", "not positive");
  check_fault_error("max_age = 0.6", "max_age = 1e300", "guard.max_age", outside + "[0, 86400] s");
  check_fault_error("predict_limit = 1.2", "predict_limit = -1", "guard.predict_limit",
                    "not positive");
  check_fault_error("position_tolerance = 0.15", "position_tolerance = -1",
                    "guard.position_tolerance", outside + "[0, 100] m");
  check_fault_error("budget = \"wall-clock\"", "budget = \"fast\"", "solver.budget",
                    "'fast' is not a solve budget (iterations or wall-clock)");
  check_fault_error("iterations = 120", "iterations = 0", "solver.iterations",
                    "0 is outside the allowed range [1, 100000]");
  check_fault_error("milliseconds = 60.0", "milliseconds = 0", "solver.milliseconds",
                    "not positive");
  check_fault_error("objects = \"measured\"", "objects = \"kalman\"", "prediction.objects",
                    "'kalman' is not an object prediction (tracked or measured)");
  check_fault_error("objects = \"measured\"", "objects = false", "prediction.objects",
                    "expected a string");
  check_fault_error("objects = \"measured\"", "objects = \"measured\"\nhorizon = 2",
                    "prediction.horizon", "unknown key", 1);
  check_fault_error("object_speed = 1.8", "object_speed = 0", "monitor.object_speed",
                    "not positive");
  check_fault_error("lag = 0.05", "lag = -0.1", "monitor.lag", outside + "[0, 10] s");
  check_fault_error("margin = 0.2", "margin = inf", "monitor.margin", "not a finite number");
  check_fault_error("position_tolerance = 0.12", "position_tolerance = -1",
                    "monitor.position_tolerance", outside + "[0, 100] m");
  check_fault_error("lag = 0.05", "lag = 0.05\nlatency = 0.1", "monitor.latency", "unknown key", 1);
  check_fault_error("[faults.missed]", "[faults.mised]", "faults.mised", "unknown key");
  check_fault_error("rate = 0.02", "rate = 0.02\nsamples = 3", "faults.missed.samples",
                    "unknown key", 1);
}

TEST_CASE("any number of the fault tables replaced by an extreme value is read or refused") {
  const int tried = rmpc::testing::for_each_extreme_number(
      with_faults(), [](const std::string& text, int line, const std::string& mutated) {
        INFO("line " << line << ": " << mutated);
        try {
          (void)parse_scenario(text, "m.toml", kScenarios);
        } catch (const ConfigError&) {
        }
      });
  CHECK(tried > 300);
}
