#include "motion_reader.h"

#include "rmpc/sim/drawn_motion_reader.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "rmpc/config/plausible_range.h"
#include "rmpc/sim/motion_paths.h"
#include "rmpc/sim/random_stream.h"

namespace rmpc::sim {
namespace {

using config::toml_reader::join;
using config::toml_reader::Reader;
using config::toml_reader::Table;
namespace limits = config::limits;

// Walkers' streams of random.seed: apart from those of the drawn objects and the sensor.
constexpr std::uint64_t kWalkerStream = 1u << 20;
// Rounding in a path's speeds and accelerations is not an excess.
constexpr double kBoundTolerance = 1e-9;

Eigen::Vector2d pair_in(const Reader& r, const Table& tb, std::string_view key,
                        const std::array<std::string_view, 2>& names,
                        const config::PlausibleRange& range) {
  const auto p = r.numbers_in<2>(tb, key, names, range);
  return {p[0], p[1]};
}

// A speed (of a leg, a velocity) must not exceed the declared top speed.
void check_speed(const Reader& r, const Table& tb, std::string_view key, double speed, double top) {
  if (speed > top)
    r.fail(Reader::line(tb, key), join(tb.path, key),
           fmt::format("speed {:g} m/s is above the motion's top_speed {:g} m/s", speed, top));
}

std::vector<Waypoint> read_waypoints(const Reader& r, const Table& tb, std::string_view key,
                                     double top_speed, const double* shared_speed) {
  const auto items = r.tables(tb, key);
  if (items.empty() || items.size() > static_cast<std::size_t>(limits::kMaxWaypoints))
    r.fail(Reader::line(tb, key), join(tb.path, key),
           fmt::format("{} waypoints, outside the allowed range [1, {}]", items.size(),
                       limits::kMaxWaypoints));
  std::vector<Waypoint> out;
  for (const Table& w : items) {
    Waypoint p;
    if (shared_speed) {
      r.expect_keys(w, {"point"});
      p.speed = *shared_speed;
    } else {
      r.expect_keys(w, {"point", "speed", "pause"});
      p.speed = r.number_in(w, "speed", limits::kSpeed);
      r.positive(w, "speed", p.speed);
      check_speed(r, w, "speed", p.speed, top_speed);
      p.pause = r.number_in(w, "pause", limits::kDuration);
    }
    p.point = pair_in(r, w, "point", {"x", "y"}, limits::kCoordinate);
    out.push_back(p);
  }
  return out;
}

GroupFormation read_formation(const Reader& r, const Table& tb) {
  GroupFormation f;
  f.members = r.integer_in(tb, "members", 1, limits::kMaxGroupMembers);
  const std::string formation = r.string(tb, "formation");
  if (formation != "side" && formation != "file")
    r.fail(Reader::line(tb, "formation"), join(tb.path, "formation"),
           fmt::format("'{}' is not a formation (expected \"side\" or \"file\")", formation));
  f.in_file = formation == "file";
  f.spacing = r.number_in(tb, "spacing", limits::kLength);
  f.split_time = r.number_or_infinity(tb, "split_time");
  if (std::isfinite(f.split_time)) r.check_range(tb, "split_time", f.split_time, limits::kDuration);
  f.split_angle = r.number_in(tb, "split_angle", limits::kAngle);
  return f;
}

// The path the model built must keep the bounds the file declares (each model is built to).
void check_bounds(const Reader& r, const Table& tb, const Cylinder& c) {
  const double speed = path_top_speed(c.path, c.t_end);
  const double accel = path_top_acceleration(c.path);
  if (speed > c.top_speed * (1.0 + kBoundTolerance) + kBoundTolerance ||
      accel > c.top_acceleration * (1.0 + kBoundTolerance) + kBoundTolerance)
    r.fail(Reader::line(tb, "model"), join(tb.path, "model"),
           fmt::format("the path reaches {:g} m/s and {:g} m/s^2, beyond the declared top_speed "
                       "{:g} m/s and top_acceleration {:g} m/s^2",
                       speed, accel, c.top_speed, c.top_acceleration));
}

void count_segments(const Reader& r, const Table& tb, std::int64_t& segments, std::int64_t more) {
  segments += more;
  if (segments > limits::kMaxPathSegments)
    r.fail(Reader::line(tb, "model"), join(tb.path, "model"),
           fmt::format("the objects' paths have {} segments so far, more than the limit of {} "
                       "per scenario: lengthen the walkers' step or shorten max_time",
                       segments, limits::kMaxPathSegments));
}

WalkerMotion read_walker(const Reader& r, const Table& tb, const Scenario& s) {
  WalkerMotion w;
  w.reversion = r.number_in(tb, "reversion", limits::kReversionRate);
  w.wander = r.number_in(tb, "wander", limits::kObjectAcceleration);
  w.step = r.number_in(tb, "step", limits::kDuration);
  if (!(w.step >= s.arm.dt))
    r.fail(Reader::line(tb, "step"), join(tb.path, "step"),
           fmt::format("{} s is shorter than one sample time ({} s)", w.step, s.arm.dt));
  return w;
}

}  // namespace

DrawnMotion read_drawn_motion(const Reader& r, const Table& random, const Scenario& s) {
  return read_drawn_motion_table(r, r.table(random, "motion"), s, s.random.count,
                                 s.random.speed_min);
}

DrawnMotion read_drawn_motion_table(const Reader& r, const Table& tb, const Scenario& s, int count,
                                    double speed_min) {
  const std::string model = r.string(tb, "model");
  DrawnMotion m;
  if (model == "walker") {
    r.expect_keys(tb, {"model", "top_acceleration", "reversion", "wander", "step"});
    m.kind = DrawnMotionKind::kWalker;
    const WalkerMotion w = read_walker(r, tb, s);
    m.reversion = w.reversion, m.wander = w.wander, m.step = w.step;
    // Each drawn walker has a segment per step while it crosses the detection circle.
    const double crossing = 2.0 * s.detection_radius / speed_min;
    const double per_object = std::ceil(crossing / m.step) + 1.0;
    if (per_object * count > static_cast<double>(limits::kMaxPathSegments))
      r.fail(Reader::line(tb, "step"), join(tb.path, "step"),
             fmt::format("{} drawn walkers of up to {:.0f} segments (a crossing of {:.3g} s at "
                         "the least speed, in steps of {} s) exceed the limit of {} per scenario",
                         count, per_object, crossing, m.step, limits::kMaxPathSegments));
  } else if (model == "stop_and_go") {
    r.expect_keys(tb, {"model", "top_acceleration", "pause"});
    m.kind = DrawnMotionKind::kStopAndGo;
    const auto pause = r.range(tb, "pause");
    (void)r.numbers_in<2>(tb, "pause", {"min", "max"}, limits::kDuration);
    m.pause_min = pause.lower, m.pause_max = pause.upper;
  } else if (model == "cart") {
    r.expect_keys(tb, {"model", "top_acceleration", "legs"});
    m.kind = DrawnMotionKind::kCart;
    m.legs = r.integer_in(tb, "legs", 1, kMaxCartLegs);
  } else if (model == "approach" || model == "keep_away") {
    r.expect_keys(tb, {"model", "top_acceleration", "distance"});
    m.kind = model == "approach" ? DrawnMotionKind::kApproach : DrawnMotionKind::kKeepAway;
    m.distance = r.number_in(tb, "distance", limits::kNonNegativeLength);
  } else {
    r.fail(Reader::line(tb, "model"), join(tb.path, "model"),
           fmt::format("'{}' is not a motion model for drawn objects (expected one of: walker, "
                       "stop_and_go, cart, approach, keep_away)",
                       model));
  }
  m.top_acceleration = r.number_in(tb, "top_acceleration", limits::kObjectAcceleration);
  return m;
}

void draw_walker(Cylinder& c, const Scenario& s) {
  const double until = std::min(c.t_end, std::max(s.max_time, c.t_start));
  c.path =
      walker_path(c.p0, c.t_start, until, *c.walker, c.top_speed, c.top_acceleration,
                  derived_seed(s.random.seed, kWalkerStream + static_cast<std::uint64_t>(c.id)));
}

std::vector<Cylinder> read_motion(const Reader& r, const Table& object, const Cylinder& base,
                                  const Scenario& s, std::int64_t& segments) {
  const Table tb = r.table(object, "motion");
  const std::string model = r.string(tb, "model");
  Cylinder c = base;
  c.top_speed = r.number_in(tb, "top_speed", limits::kSpeed);
  c.top_acceleration = r.number_in(tb, "top_acceleration", limits::kObjectAcceleration);
  std::vector<Cylinder> out;
  if (model == "waypoints" || model == "cart" || model == "group") {
    const bool cart = model == "cart";
    if (cart)
      r.expect_keys(tb, {"model", "top_speed", "top_acceleration", "speed", "aisle"});
    else if (model == "group")
      r.expect_keys(tb, {"model", "top_speed", "top_acceleration", "waypoints", "members",
                         "formation", "spacing", "split_time", "split_angle"});
    else
      r.expect_keys(tb, {"model", "top_speed", "top_acceleration", "waypoints"});
    double speed = 0.0;
    if (cart) {
      speed = r.number_in(tb, "speed", limits::kSpeed);
      r.positive(tb, "speed", speed);
      check_speed(r, tb, "speed", speed, c.top_speed);
    }
    const auto waypoints =
        read_waypoints(r, tb, cart ? "aisle" : "waypoints", c.top_speed, cart ? &speed : nullptr);
    count_segments(r, tb, segments, 4 * static_cast<std::int64_t>(waypoints.size()) + 1);
    c.path = waypoint_path(c.p0, c.t_start, waypoints, c.top_acceleration);
    if (model == "group") {
      const GroupFormation f = read_formation(r, tb);
      count_segments(r, tb, segments, static_cast<std::int64_t>(c.path.size()) * f.members);
      out = group_members(c, waypoints, f);
    } else {
      out.push_back(std::move(c));
    }
  } else if (model == "walker") {
    r.expect_keys(tb, {"model", "top_speed", "top_acceleration", "mean_velocity", "reversion",
                       "wander", "step"});
    WalkerMotion w = read_walker(r, tb, s);
    w.mean_velocity = pair_in(r, tb, "mean_velocity", {"vx", "vy"}, limits::kVelocity);
    check_speed(r, tb, "mean_velocity", w.mean_velocity.norm(), c.top_speed);
    const double until = std::min(c.t_end, std::max(s.max_time, c.t_start));
    count_segments(r, tb, segments,
                   static_cast<std::int64_t>(std::ceil((until - c.t_start) / w.step)) + 1);
    c.walker = w;
    draw_walker(c, s);
    out.push_back(std::move(c));
  } else if (model == "keep_away" || model == "approach") {
    r.expect_keys(tb, {"model", "top_speed", "top_acceleration", "velocity", "distance"});
    c.reaction.kind = model == "approach" ? ReactionKind::kApproach : ReactionKind::kKeepAway;
    c.reaction.walk = pair_in(r, tb, "velocity", {"vx", "vy"}, limits::kVelocity);
    check_speed(r, tb, "velocity", c.reaction.walk.norm(), c.top_speed);
    c.reaction.distance = r.number_in(tb, "distance", limits::kNonNegativeLength);
    // One segment per sample at most, added as the run goes.
    count_segments(r, tb, segments, std::max<std::int64_t>(1, max_samples(s)));
    c.path = {MotionSegment{c.t_start, c.p0, c.reaction.walk, Eigen::Vector2d::Zero()}};
    out.push_back(std::move(c));
  } else {
    r.fail(Reader::line(tb, "model"), join(tb.path, "model"),
           fmt::format("'{}' is not a motion model (expected one of: waypoints, cart, walker, "
                       "group, keep_away, approach)",
                       model));
  }
  for (const Cylinder& o : out) check_bounds(r, tb, o);
  return out;
}

}  // namespace rmpc::sim
