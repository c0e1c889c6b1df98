#include "rmpc/sim/scenario.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "motion_reader.h"
#include "object_generator.h"
#include "rmpc/config/config_error.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/config/toml_reader.h"
#include "rmpc/control/arm_inverse_kinematics.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/sim/fault_reader.h"

namespace rmpc::sim {
namespace {

using config::ConfigError;
using config::toml_reader::join;
using config::toml_reader::line_of;
using config::toml_reader::Reader;
using config::toml_reader::Table;

namespace limits = config::limits;
using config::PlausibleRange;
using model::Interval;

// A [min, max] range with min positive (strictly) or not negative, both ends in `range`.
Interval range_in(const Reader& r, const Table& tb, std::string_view key,
                  const PlausibleRange& range, bool strictly) {
  const Interval v = r.range(tb, key);
  if (strictly)
    r.positive(tb, key, v.lower);
  else
    r.non_negative(tb, key, v.lower);
  (void)r.numbers_in<2>(tb, key, {"min", "max"}, range);
  return v;
}

// "<file>:<line>: warning: <key>: <message>", as a compiler words it.
void warn(const Reader& r, Scenario& s, const Table& tb, std::string_view key,
          const std::string& message) {
  s.warnings.push_back(fmt::format("{}:{}: warning: {}: {}", r.file(), Reader::line(tb, key),
                                   join(tb.path, key), message));
}

Eigen::Vector3d point(const Reader& r, const Table& tb, std::string_view key) {
  const auto p = r.numbers_in<3>(tb, key, {"x", "y", "z"}, limits::kCoordinate);
  return {p[0], p[1], p[2]};
}

Eigen::Vector2d planar(const Reader& r, const Table& tb, std::string_view key,
                       const std::array<std::string_view, 2>& names, const PlausibleRange& range) {
  const auto p = r.numbers_in<2>(tb, key, names, range);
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

// Returns the nominal trajectory's duration (s).
double read_task(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "task");
  r.expect_keys(tb, {"home", "pick", "place", "approach_height", "dwell", "cycles"});
  auto& t = s.task;
  t.home = point(r, tb, "home");
  t.pick = point(r, tb, "pick");
  t.place = point(r, tb, "place");
  check_reachable(r, tb, "home", t.home, s.arm);
  check_reachable(r, tb, "pick", t.pick, s.arm);
  check_reachable(r, tb, "place", t.place, s.arm);
  t.approach_height = r.positive_in(tb, "approach_height", limits::kLength);
  const double top_z = std::max(t.pick.z(), t.place.z()) + t.approach_height;
  if (top_z > s.arm.z_max)
    r.fail(
        Reader::line(tb, "approach_height"), join(tb.path, "approach_height"),
        fmt::format("the approach point at height {} is above the ceiling {}", top_z, s.arm.z_max));
  t.dwell = r.non_negative_in(tb, "dwell", limits::kDuration);
  t.cycles = r.integer_in(tb, "cycles", 1, limits::kMaxCycles);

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
    const control::NominalTrajectory nominal(s.arm, t);
    s.x0 = nominal.start_state();
    return nominal.duration();
  } catch (const std::invalid_argument& e) {
    r.fail(line_of(tb.t), tb.path, fmt::format("no nominal trajectory: {}", e.what()));
  }
}

// Drawn objects cross the detection circle along a chord; the shortest one, at the largest miss
// distance and the highest speed, must last a sample, or such objects may never be measured.
void check_crossing(const Reader& r, const Table& tb, const Scenario& s) {
  const RandomObjects& g = s.random;
  const double chord =
      2.0 * std::sqrt(s.detection_radius * s.detection_radius - g.miss_max * g.miss_max);
  const double crossing = chord / g.speed_max;
  if (!(crossing >= s.arm.dt))
    r.fail(Reader::line(tb, "speed"), join(tb.path, "speed"),
           fmt::format("an object at max speed {} m/s on a path at the max miss distance {} m is "
                       "inside the detection radius {} m for {:.3g} s, less than one sample time "
                       "({} s): it may never be measured",
                       g.speed_max, g.miss_max, s.detection_radius, crossing, s.arm.dt));
}

void read_random(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "random");
  r.expect_keys(tb, {"seed", "count", "start", "height", "speed", "radius", "miss_distance",
                     "station_clearance", "motion"});
  auto& g = s.random;
  g.seed = r.unsigned_integer(tb, "seed");
  g.count = r.integer_in(tb, "count", 0, limits::kMaxObjects);
  const auto start = range_in(r, tb, "start", limits::kDuration, false);
  const auto height = range_in(r, tb, "height", limits::kLength, true);
  const auto speed = range_in(r, tb, "speed", limits::kSpeed, true);
  const auto radius = range_in(r, tb, "radius", limits::kLength, true);
  const auto miss = range_in(r, tb, "miss_distance", limits::kNonNegativeLength, false);
  if (!(miss.upper < s.detection_radius))
    r.fail(
        Reader::line(tb, "miss_distance"), join(tb.path, "miss_distance"),
        fmt::format("max {} is not below the detection radius {}", miss.upper, s.detection_radius));
  g.start_min = start.lower, g.start_max = start.upper;
  g.height_min = height.lower, g.height_max = height.upper;
  g.speed_min = speed.lower, g.speed_max = speed.upper;
  g.radius_min = radius.lower, g.radius_max = radius.upper;
  g.miss_min = miss.lower, g.miss_max = miss.upper;
  g.station_clearance = r.non_negative_in(tb, "station_clearance", limits::kNonNegativeLength);
  g.stations = {s.task.pick.head<2>(), s.task.place.head<2>()};
  if (g.count > 0) check_crossing(r, tb, s);
  if (tb.t.get("motion") != nullptr) g.motion = read_drawn_motion(r, tb, s);
}

void read_sensor(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "sensor");
  r.expect_keys(tb, {"seed", "delay_min", "delay_max", "error_scale"});
  auto& n = s.sensor;
  n.seed = r.unsigned_integer(tb, "seed");
  n.delay_min = r.non_negative_in(tb, "delay_min", limits::kDuration);
  n.delay_max = r.number(tb, "delay_max");
  if (n.delay_max < n.delay_min)
    r.fail(Reader::line(tb, "delay_max"), join(tb.path, "delay_max"),
           fmt::format("{} is below delay_min {}", n.delay_max, n.delay_min));
  r.check_range(tb, "delay_max", n.delay_max, limits::kDuration);
  n.error_scale = r.number_in(tb, "error_scale", limits::kFraction);

  // The RMPC extrapolates a measurement over its age, then over the horizon, and grows its
  // margins with both: a delay as long as the horizon outweighs what it plans ahead.
  const double horizon = s.arm.horizon * s.arm.dt;
  if (n.delay_max >= horizon)
    warn(r, s, tb, "delay_max",
         fmt::format("{} s is at or beyond the horizon's length N * dt = {} * {} = {} s: a "
                     "measurement may be older than the whole prediction, so an object is seen "
                     "up to {} s after it enters the detection circle, and the margins the RMPC "
                     "grows with a measurement's age (delta_v * (age + i dt)) are wider at the "
                     "horizon's first stage than a fresh measurement's at its last",
                     n.delay_max, s.arm.horizon, s.arm.dt, horizon, n.delay_max));
}

void read_ssm(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "ssm");
  r.expect_keys(tb, {"r2", "r3", "slow_factor", "repulsive_gain"});
  auto& m = s.ssm;
  m.r2 = r.positive_in(tb, "r2", limits::kLength);
  m.r3 = r.positive_in(tb, "r3", limits::kLength);
  if (!(m.r3 < m.r2))
    r.fail(Reader::line(tb, "r3"), join(tb.path, "r3"),
           fmt::format("{} is not below r2 = {}", m.r3, m.r2));
  m.slow_factor = r.positive_in(tb, "slow_factor", limits::kFraction);
  m.repulsive_gain = r.non_negative_in(tb, "repulsive_gain", limits::kWeight);
}

// A listed object: straight at its velocity, or moving as its motion table says (a group
// listing all its members).
std::vector<Cylinder> read_object(const Reader& r, const Table& tb, const Scenario& s,
                                  std::int64_t& segments) {
  const bool moving = tb.t.get("motion") != nullptr;
  if (moving)
    r.expect_keys(tb, {"position", "motion", "radius", "height", "start", "end"});
  else
    r.expect_keys(tb, {"position", "velocity", "radius", "height", "start", "end"});
  Cylinder c;
  c.id = static_cast<int>(s.objects.size());
  c.p0 = planar(r, tb, "position", {"x", "y"}, limits::kCoordinate);
  if (!moving) {
    c.v = planar(r, tb, "velocity", {"vx", "vy"}, limits::kVelocity);
    if (!(c.v.norm() <= limits::kSpeed.upper))
      r.fail(Reader::line(tb, "velocity"), join(tb.path, "velocity"),
             fmt::format("speed {:g} m/s is above the limit of {} m/s", c.v.norm(),
                         limits::kSpeed.upper));
  }
  c.radius = r.positive_in(tb, "radius", limits::kLength);
  c.height = r.positive_in(tb, "height", limits::kLength);
  c.t_start = r.non_negative_in(tb, "start", limits::kDuration);
  c.t_end = r.number_or_infinity(tb, "end");
  if (!(c.t_end > c.t_start))
    r.fail(Reader::line(tb, "end"), join(tb.path, "end"),
           fmt::format("{} is not after start = {}", c.t_end, c.t_start));
  if (std::isfinite(c.t_end)) r.check_range(tb, "end", c.t_end, limits::kDuration);
  if (!moving) return {c};
  return read_motion(r, tb, c, s, segments);
}

void read_simulation(const Reader& r, const Table& top, Scenario& s) {
  const Table sim = r.table(top, "simulation");
  r.expect_keys(sim, {"max_time", "substeps"});
  s.max_time = r.number_in(sim, "max_time", limits::kDuration);
  if (!(s.max_time >= s.arm.dt))
    r.fail(Reader::line(sim, "max_time"), join(sim.path, "max_time"),
           fmt::format("{} is shorter than one sample time ({})", s.max_time, s.arm.dt));
  s.substeps = r.integer_in(sim, "substeps", 1, limits::kMaxSubsteps);
}

// The listed objects, then the drawn ones; their number is checked before any is stored.
void read_objects(const Reader& r, const Table& top, Scenario& s) {
  const auto listed = r.tables(top, "objects");
  if (listed.size() > static_cast<std::size_t>(limits::kMaxObjects))
    r.fail(Reader::line(top, "objects"), "objects",
           fmt::format("{} listed objects, more than the limit of {}", listed.size(),
                       limits::kMaxObjects));
  const Table random = r.table(top, "random");
  const auto total = static_cast<std::int64_t>(listed.size()) + s.random.count;
  if (total > limits::kMaxObjects)
    r.fail(Reader::line(random, "count"), join(random.path, "count"),
           fmt::format("{} listed objects and {} drawn ones are {}, more than the limit of {}",
                       listed.size(), s.random.count, total, limits::kMaxObjects));
  if (s.random.count > 0 && !(s.random.start_min < s.max_time))
    r.fail(Reader::line(random, "start"), join(random.path, "start"),
           fmt::format("no drawn object starts before max_time = {} s (min {} s)", s.max_time,
                       s.random.start_min));
  s.objects.reserve(static_cast<std::size_t>(total));
  std::int64_t segments = 0;
  for (const Table& o : listed) {
    std::vector<Cylinder> read = read_object(r, o, s, segments);
    const double start = read.front().t_start;
    for (Cylinder& c : read) s.objects.push_back(std::move(c));
    const auto so_far = static_cast<std::int64_t>(s.objects.size()) + s.random.count;
    if (so_far > limits::kMaxObjects)
      r.fail(Reader::line(o, "motion"), join(o.path, "motion"),
             fmt::format("the group makes {} objects with the others listed and drawn, more than "
                         "the limit of {}",
                         so_far, limits::kMaxObjects));
    if (start >= s.max_time)
      warn(r, s, o, "start",
           fmt::format("{} s is at or after max_time = {} s: the object never appears in the run",
                       start, s.max_time));
  }
  s.listed_objects = s.objects.size();

  // The run's work, now that the objects are known: refused before anything is drawn or run.
  if (const auto excess = run_limit_excess(s)) {
    const Table sim = r.table(top, "simulation");
    r.fail(Reader::line(sim, "max_time"), join(sim.path, "max_time"), *excess);
  }
  try {
    draw_objects(s.random, s.detection_radius, static_cast<int>(s.objects.size()), s.objects);
  } catch (const std::invalid_argument& e) {
    r.fail(Reader::line(random, "station_clearance"), join(random.path, "station_clearance"),
           e.what());
  }
}

Scenario read(const Reader& r, const toml::table& root, const std::filesystem::path& base_dir) {
  Scenario s;
  const Table top{root, ""};
  r.expect_keys(top, {"name", "arm", "objects", "task", "detection", "random", "sensor", "safety",
                      "ssm", "simulation", "faults", "guard", "solver", "prediction", "monitor"});
  s.name = r.string(top, "name");
  s.arm = arm_file(r, top, base_dir, s.arm_file);
  const double nominal_duration = read_task(r, top, s);

  const Table det = r.table(top, "detection");
  r.expect_keys(det, {"radius"});
  s.detection_radius = r.positive_in(det, "radius", limits::kLength);
  if (!(s.detection_radius > s.arm.r_arm))
    r.fail(Reader::line(det, "radius"), join(det.path, "radius"),
           fmt::format("{} does not enclose the arm's reach radius {}", s.detection_radius,
                       s.arm.r_arm));

  read_random(r, top, s);
  read_sensor(r, top, s);

  const Table safety = r.table(top, "safety");
  r.expect_keys(safety, {"link_radius"});
  s.link_radius = r.positive_in(safety, "link_radius", limits::kLength);

  read_ssm(r, top, s);
  read_simulation(r, top, s);
  if (nominal_duration > s.max_time) {
    const Table sim = r.table(top, "simulation");
    warn(r, s, sim, "max_time",
         fmt::format("{} s is shorter than the task's nominal trajectory ({} s): the run ends "
                     "before the nominal trajectory does, so the task is not expected to be done",
                     s.max_time, nominal_duration));
  }
  read_optional_tables(r, top, s);
  read_objects(r, top, s);
  check_fault_objects(r, top, s);
  if (s.faults.any && !s.guard)
    s.warnings.push_back(fmt::format(
        "{}:{}: warning: faults: faults are injected but there is no [guard]: the controllers "
        "take every measurement as it comes",
        r.file(), line_of(r.table(top, "faults").t)));
  return s;
}

}  // namespace

Scenario reseeded(const Scenario& scenario, std::uint64_t seed) {
  Scenario s = scenario;
  s.random.seed = seed;
  s.sensor.seed = seed;
  s.objects.resize(s.listed_objects);
  for (Cylinder& c : s.objects)
    if (c.walker) draw_walker(c, s);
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
  const toml::table root = r.parse(toml_text);
  return read(r, root, base_dir);
}

Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(config::toml_reader::read_file(path), path.string(), path.parent_path());
}

std::vector<Cylinder> moving_objects(const Scenario& s) {
  const double k = s.faults.speed_factor;
  std::vector<Cylinder> out = s.objects;
  if (k == 1.0) return out;
  for (Cylinder& c : out) {
    c.v *= k;
    if (std::isfinite(c.t_end)) c.t_end = c.t_start + (c.t_end - c.t_start) / k;
  }
  return out;
}

double acceleration_bound(const Scenario& s) {
  double a = s.random.motion && s.random.count > 0 ? s.random.motion->top_acceleration : 0.0;
  for (const Cylinder& c : s.objects) a = std::max(a, c.acceleration_bound());
  return a;
}

std::int64_t max_samples(const Scenario& s) {
  const double n = std::ceil(s.max_time / s.arm.dt - 1e-9);
  // Saturated (nan too), so that an absurd scenario built in code is too long, not an overflow.
  constexpr double kMost = 9e18;
  if (!(n < kMost)) return std::numeric_limits<std::int64_t>::max();
  return n > 0.0 ? static_cast<std::int64_t>(n) : 0;
}

std::optional<std::string> run_limit_excess(const Scenario& s) {
  const std::int64_t samples = max_samples(s);
  // While loading, the drawn objects are not there yet; a scenario built in code may list all.
  const auto objects = std::max(static_cast<std::int64_t>(s.objects.size()),
                                static_cast<std::int64_t>(s.listed_objects) + s.random.count);
  if (samples > config::limits::kMaxSamplesPerRun)
    return fmt::format(
        "max_time = {} s at sample_time = {} s is {} samples (max_time / sample_time), more than "
        "the limit of {} per run",
        s.max_time, s.arm.dt, samples, config::limits::kMaxSamplesPerRun);
  if (samples * s.substeps > config::limits::kMaxSubstepsPerRun)
    return fmt::format(
        "{} samples (max_time / sample_time) times {} substeps are {} clearance steps, more than "
        "the limit of {} per run: shorten max_time or lower substeps",
        samples, s.substeps, samples * s.substeps, config::limits::kMaxSubstepsPerRun);
  if (samples * objects > config::limits::kMaxObjectStatesPerRun)
    return fmt::format(
        "{} samples of {} objects are {} recorded object states, more than the limit of {} per "
        "run: shorten max_time or use fewer objects",
        samples, objects, samples * objects, config::limits::kMaxObjectStatesPerRun);
  return std::nullopt;
}

}  // namespace rmpc::sim
