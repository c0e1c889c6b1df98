#include "rmpc/sim/scenario.h"

#include <catch2/catch.hpp>

#include "replace_line.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

#include "rmpc/config/config_error.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/sim/arm_clearance.h"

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
  check_error(with_line(17, "count = -1"), 17, "random.count", "below 0");
  check_error(with_line(16, "seed = -3"), 16, "random.seed", "negative");
  check_error(with_line(28, "delay_max = 0.01"), 28, "sensor.delay_max", "below delay_min");
  check_error(with_line(27, "delay_min = -0.1"), 27, "sensor.delay_min", "negative");
  check_error(with_line(29, "error_scale = 1.5"), 29, "sensor.error_scale", "outside [0, 1]");
  check_error(with_line(32, "link_radius = 0"), 32, "safety.link_radius", "not positive");
  check_error(with_line(36, "r3 = 3.0"), 36, "ssm.r3", "not below r2");
  check_error(with_line(37, "slow_factor = 1.5"), 37, "ssm.slow_factor", "outside [0, 1]");
  check_error(with_line(38, "repulsive_gain = -1"), 38, "ssm.repulsive_gain", "negative");
  check_error(with_line(41, "max_time = 0.05"), 41, "simulation.max_time", "shorter than one");
  check_error(with_line(42, "substeps = 0"), 42, "simulation.substeps", "below 1");
  check_error(with_line(13, "radius = 4.0"), 13, "detection.radius", "does not enclose");
  check_error(with_line(10, "cycles = 0"), 10, "task.cycles", "below 1");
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
  const auto dir = std::filesystem::temp_directory_path() / "rmpc_scenario_test";
  std::filesystem::create_directories(dir);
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
