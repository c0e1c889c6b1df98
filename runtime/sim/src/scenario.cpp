#include "rmpc/sim/scenario.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "object_generator.h"
#include "rmpc/config/config_error.h"
#include "rmpc/config/toml_reader.h"
#include "rmpc/control/arm_inverse_kinematics.h"
#include "rmpc/control/nominal_trajectory.h"

namespace rmpc::sim {
namespace {

using config::ConfigError;
using config::toml_reader::join;
using config::toml_reader::line_of;
using config::toml_reader::Reader;
using config::toml_reader::Table;

Eigen::Vector3d point(const Reader& r, const Table& tb, std::string_view key) {
  const auto p = r.numbers<3>(tb, key, {"x", "y", "z"});
  return {p[0], p[1], p[2]};
}

Eigen::Vector2d planar(const Reader& r, const Table& tb, std::string_view key,
                       const std::array<std::string_view, 2>& names) {
  const auto p = r.numbers<2>(tb, key, names);
  return {p[0], p[1]};
}

// A task point must satisfy the arm's X: within the reach radius, between floor and ceiling.
void check_reachable(const Reader& r, const Table& tb, std::string_view key,
                     const Eigen::Vector3d& p, const config::ArmConfig& arm) {
  const double rho = std::hypot(p.x(), p.y());
  if (rho > arm.r_arm)
    r.fail(Reader::line(tb, key), join(tb.path, key),
           fmt::format("horizontal distance {} from the base is beyond the reach radius {}", rho,
                       arm.r_arm));
  if (p.z() < arm.z_min || p.z() > arm.z_max)
    r.fail(Reader::line(tb, key), join(tb.path, key),
           fmt::format("height {} is outside the workspace [{}, {}]", p.z(), arm.z_min, arm.z_max));
}

config::ArmConfig arm_file(const Reader& r, const Table& top, const std::filesystem::path& base_dir,
                           std::filesystem::path& resolved) {
  const std::string name = r.string(top, "arm");
  resolved = (base_dir / name).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(resolved, ec))
    r.fail(Reader::line(top, "arm"), "arm",
           fmt::format(
               "arm file {} {}", resolved.string(),
               std::filesystem::exists(resolved, ec) ? "is not a regular file" : "does not exist"));
  return config::load_arm_config(resolved);  // its errors name the arm file
}

void read_task(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "task");
  r.expect_keys(tb, {"home", "pick", "place", "approach_height", "dwell", "cycles"});
  auto& t = s.task;
  t.home = point(r, tb, "home");
  t.pick = point(r, tb, "pick");
  t.place = point(r, tb, "place");
  check_reachable(r, tb, "home", t.home, s.arm);
  check_reachable(r, tb, "pick", t.pick, s.arm);
  check_reachable(r, tb, "place", t.place, s.arm);
  t.approach_height = r.number(tb, "approach_height");
  r.positive(tb, "approach_height", t.approach_height);
  const double top_z = std::max(t.pick.z(), t.place.z()) + t.approach_height;
  if (top_z > s.arm.z_max)
    r.fail(
        Reader::line(tb, "approach_height"), join(tb.path, "approach_height"),
        fmt::format("the approach point at height {} is above the ceiling {}", top_z, s.arm.z_max));
  t.dwell = r.number(tb, "dwell");
  r.non_negative(tb, "dwell", t.dwell);
  t.cycles = r.integer_at_least(tb, "cycles", 1);

  const control::ArmInverseKinematics ik(s.arm);
  const Eigen::Vector3d up(0.0, 0.0, t.approach_height);
  const std::pair<const char*, Eigen::Vector3d> points[] = {
      {"home", t.home}, {"pick", t.pick}, {"place", t.place}};
  for (const auto& [key, p] : points) {
    if (!ik.try_solve(p))
      r.fail(Reader::line(tb, key), join(tb.path, key),
             fmt::format("({}, {}, {}) cannot be reached with the gripper vertical within the "
                         "joint bounds",
                         p.x(), p.y(), p.z()));
    if (key != std::string_view("home") && !ik.try_solve(p + up))
      r.fail(Reader::line(tb, "approach_height"), join(tb.path, "approach_height"),
             fmt::format("the point {} m above the {} cannot be reached with the gripper vertical "
                         "within the joint bounds",
                         t.approach_height, key));
  }
  try {
    s.x0 = control::NominalTrajectory(s.arm, t).start_state();
  } catch (const std::invalid_argument& e) {
    r.fail(line_of(tb.t), tb.path, fmt::format("no nominal trajectory: {}", e.what()));
  }
}

void read_random(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "random");
  r.expect_keys(tb, {"seed", "count", "start", "height", "speed", "radius", "miss_distance",
                     "station_clearance"});
  auto& g = s.random;
  g.seed = r.unsigned_integer(tb, "seed");
  g.count = r.integer_at_least(tb, "count", 0);
  const auto start = r.range(tb, "start");
  r.non_negative(tb, "start", start.lower);
  const auto height = r.range(tb, "height");
  r.positive(tb, "height", height.lower);
  const auto speed = r.range(tb, "speed");
  r.positive(tb, "speed", speed.lower);
  const auto radius = r.range(tb, "radius");
  r.positive(tb, "radius", radius.lower);
  const auto miss = r.range(tb, "miss_distance");
  r.non_negative(tb, "miss_distance", miss.lower);
  if (!(miss.upper < s.detection_radius))
    r.fail(
        Reader::line(tb, "miss_distance"), join(tb.path, "miss_distance"),
        fmt::format("max {} is not below the detection radius {}", miss.upper, s.detection_radius));
  g.start_min = start.lower, g.start_max = start.upper;
  g.height_min = height.lower, g.height_max = height.upper;
  g.speed_min = speed.lower, g.speed_max = speed.upper;
  g.radius_min = radius.lower, g.radius_max = radius.upper;
  g.miss_min = miss.lower, g.miss_max = miss.upper;
  g.station_clearance = r.number(tb, "station_clearance");
  r.non_negative(tb, "station_clearance", g.station_clearance);
  g.stations = {s.task.pick.head<2>(), s.task.place.head<2>()};
}

void read_sensor(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "sensor");
  r.expect_keys(tb, {"seed", "delay_min", "delay_max", "error_scale"});
  auto& n = s.sensor;
  n.seed = r.unsigned_integer(tb, "seed");
  n.delay_min = r.number(tb, "delay_min");
  r.non_negative(tb, "delay_min", n.delay_min);
  n.delay_max = r.number(tb, "delay_max");
  if (n.delay_max < n.delay_min)
    r.fail(Reader::line(tb, "delay_max"), join(tb.path, "delay_max"),
           fmt::format("{} is below delay_min {}", n.delay_max, n.delay_min));
  n.error_scale = r.number(tb, "error_scale");
  r.within(tb, "error_scale", n.error_scale, 0.0, 1.0);
}

void read_ssm(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "ssm");
  r.expect_keys(tb, {"r2", "r3", "slow_factor", "repulsive_gain"});
  auto& m = s.ssm;
  m.r2 = r.number(tb, "r2");
  r.positive(tb, "r2", m.r2);
  m.r3 = r.number(tb, "r3");
  r.positive(tb, "r3", m.r3);
  if (!(m.r3 < m.r2))
    r.fail(Reader::line(tb, "r3"), join(tb.path, "r3"),
           fmt::format("{} is not below r2 = {}", m.r3, m.r2));
  m.slow_factor = r.number(tb, "slow_factor");
  r.positive(tb, "slow_factor", m.slow_factor);
  r.within(tb, "slow_factor", m.slow_factor, 0.0, 1.0);
  m.repulsive_gain = r.number(tb, "repulsive_gain");
  r.non_negative(tb, "repulsive_gain", m.repulsive_gain);
}

Cylinder read_object(const Reader& r, const Table& tb, int id) {
  r.expect_keys(tb, {"position", "velocity", "radius", "height", "start", "end"});
  Cylinder c;
  c.id = id;
  c.p0 = planar(r, tb, "position", {"x", "y"});
  c.v = planar(r, tb, "velocity", {"vx", "vy"});
  c.radius = r.number(tb, "radius");
  r.positive(tb, "radius", c.radius);
  c.height = r.number(tb, "height");
  r.positive(tb, "height", c.height);
  c.t_start = r.number(tb, "start");
  r.non_negative(tb, "start", c.t_start);
  c.t_end = r.number_or_infinity(tb, "end");
  if (!(c.t_end > c.t_start))
    r.fail(Reader::line(tb, "end"), join(tb.path, "end"),
           fmt::format("{} is not after start = {}", c.t_end, c.t_start));
  return c;
}

Scenario read(const Reader& r, const toml::table& root, const std::filesystem::path& base_dir) {
  Scenario s;
  const Table top{root, ""};
  r.expect_keys(top, {"name", "arm", "objects", "task", "detection", "random", "sensor", "safety",
                      "ssm", "simulation"});
  s.name = r.string(top, "name");
  s.arm = arm_file(r, top, base_dir, s.arm_file);
  read_task(r, top, s);

  const Table det = r.table(top, "detection");
  r.expect_keys(det, {"radius"});
  s.detection_radius = r.number(det, "radius");
  if (!(s.detection_radius > s.arm.r_arm))
    r.fail(Reader::line(det, "radius"), join(det.path, "radius"),
           fmt::format("{} does not enclose the arm's reach radius {}", s.detection_radius,
                       s.arm.r_arm));

  read_random(r, top, s);
  read_sensor(r, top, s);

  const Table safety = r.table(top, "safety");
  r.expect_keys(safety, {"link_radius"});
  s.link_radius = r.number(safety, "link_radius");
  r.positive(safety, "link_radius", s.link_radius);

  read_ssm(r, top, s);

  const Table sim = r.table(top, "simulation");
  r.expect_keys(sim, {"max_time", "substeps"});
  s.max_time = r.number(sim, "max_time");
  if (!(s.max_time >= s.arm.dt))
    r.fail(Reader::line(sim, "max_time"), join(sim.path, "max_time"),
           fmt::format("{} is shorter than one sample time ({})", s.max_time, s.arm.dt));
  s.substeps = r.integer_at_least(sim, "substeps", 1);

  const auto listed = r.tables(top, "objects");
  s.objects.reserve(listed.size() + static_cast<std::size_t>(s.random.count));
  for (const Table& o : listed)
    s.objects.push_back(read_object(r, o, static_cast<int>(s.objects.size())));
  s.listed_objects = s.objects.size();
  try {
    draw_objects(s.random, s.detection_radius, static_cast<int>(s.objects.size()), s.objects);
  } catch (const std::invalid_argument& e) {
    const Table random = r.table(top, "random");
    r.fail(Reader::line(random, "station_clearance"), join(random.path, "station_clearance"),
           e.what());
  }
  return s;
}

}  // namespace

Scenario reseeded(const Scenario& scenario, std::uint64_t seed) {
  Scenario s = scenario;
  s.random.seed = seed;
  s.sensor.seed = seed;
  s.objects.resize(s.listed_objects);
  try {
    draw_objects(s.random, s.detection_radius, static_cast<int>(s.listed_objects), s.objects);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(
        fmt::format("scenario '{}': random.station_clearance: {}", s.name, e.what()));
  }
  return s;
}

Scenario parse_scenario(std::string_view toml_text, std::string_view source_name,
                        const std::filesystem::path& base_dir) {
  const Reader r{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    r.fail(line_of(e.source()), "", fmt::format("TOML syntax error: {}", e.description()));
  }
  return read(r, root, base_dir);
}

Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(config::toml_reader::read_file(path), path.string(), path.parent_path());
}

}  // namespace rmpc::sim
