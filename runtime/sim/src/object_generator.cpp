#include "object_generator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rmpc/control/arm_envelope.h"
#include "rmpc/control/arm_footprint.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/motion_paths.h"
#include "rmpc/sim/object_family.h"
#include "rmpc/sim/random_stream.h"

namespace rmpc::sim {

namespace {

// Drawings of one object before giving up on the station clearance: with a clearance that leaves
// any room, a few suffice; none in this many means the ranges leave none.
constexpr int kMaxDrawings = 10000;

// A straight path from the circle of radius r about the base, at angle phi, passing the base at
// distance miss (< r) on the given side: its start, heading and chord inside the circle.
struct Line {
  Eigen::Vector2d p0, dir;
  double chord = 0.0;
};

Line line_from(double r, double phi, double miss, double side) {
  // Heading: the inward radial direction turned by asin(miss / r), so the closest point of the
  // line to the base is at distance miss; the chord inside the circle is 2 sqrt(r^2 - miss^2).
  Line l;
  l.p0 = r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const double heading = phi + std::numbers::pi + side * std::asin(miss / r);
  l.dir = Eigen::Vector2d(std::cos(heading), std::sin(heading));
  l.chord = 2.0 * std::sqrt(r * r - miss * miss);
  return l;
}

// The time after which p0 + v t has left the circle of radius r for good (0 if it never is
// inside after t = 0).
double exit_time(const Eigen::Vector2d& p0, const Eigen::Vector2d& v, double r) {
  const double a = v.squaredNorm(), b = p0.dot(v), c = p0.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (a <= 0.0 || disc < 0.0) return 0.0;
  return std::max(0.0, (-b + std::sqrt(disc)) / a);
}

// Streams of the drawn objects' motions, one per object: apart from the lines' stream.
constexpr std::uint64_t kMotionStream = 1u << 21;

// The drawn straight object c, of index i, moving as `motion` says (DrawnMotion).
void apply_motion(const DrawnMotion& motion, const RandomObjects& spec, int i, double chord,
                  Cylinder& c) {
  const std::uint64_t seed = derived_seed(spec.seed, kMotionStream + static_cast<std::uint64_t>(i));
  c.top_speed = spec.speed_max;
  c.top_acceleration = motion.top_acceleration;
  const double speed = c.v.norm();
  switch (motion.kind) {
    case DrawnMotionKind::kWalker: {
      c.walker = WalkerMotion{c.v, motion.reversion, motion.wander, motion.step};
      c.path =
          walker_path(c.p0, c.t_start, c.t_end, *c.walker, c.top_speed, c.top_acceleration, seed);
      break;
    }
    case DrawnMotionKind::kStopAndGo: {
      const Eigen::Vector2d dir = c.v / speed;
      RandomStream rng(seed);
      const double pause = rng.uniform(motion.pause_min, motion.pause_max);
      const Waypoint stops[] = {{c.p0 + 0.5 * chord * dir, speed, pause},
                                {c.p0 + chord * dir, speed, 0.0}};
      c.path = waypoint_path(c.p0, c.t_start, stops, c.top_acceleration);
      c.t_end = std::max(c.path.back().t0, c.t_start + 1e-3);
      break;
    }
    case DrawnMotionKind::kCart: {
      const Eigen::Vector2d dir = c.v / speed;
      std::vector<Waypoint> stops;
      for (int leg = 1; leg <= motion.legs; ++leg)
        stops.push_back({c.p0 + chord * leg / motion.legs * dir, speed, 0.0});
      c.path = waypoint_path(c.p0, c.t_start, stops, c.top_acceleration);
      c.t_end = std::max(c.path.back().t0, c.t_start + 1e-3);
      break;
    }
    case DrawnMotionKind::kApproach:
    case DrawnMotionKind::kKeepAway:
      c.reaction.kind = motion.kind == DrawnMotionKind::kApproach ? ReactionKind::kApproach
                                                                  : ReactionKind::kKeepAway;
      c.reaction.distance = motion.distance;
      c.reaction.walk = c.v;
      c.path = {MotionSegment{c.t_start, c.p0, c.v, Eigen::Vector2d::Zero()}};
      break;
  }
}

}  // namespace

void draw_objects(const RandomObjects& spec, double detection_radius, int first_id,
                  std::vector<Cylinder>& out) {
  RandomStream rng(spec.seed);
  out.reserve(out.size() + static_cast<std::size_t>(spec.count));
  for (int i = 0; i < spec.count; ++i) {
    for (int drawing = 0;; ++drawing) {
      if (drawing == kMaxDrawings)
        throw std::invalid_argument(fmt::format(
            "no path in the miss_distance range keeps {} m from the pick and the place ({} "
            "drawings of object {} with seed {})",
            spec.station_clearance, kMaxDrawings, i, spec.seed));
      // A fixed number of draws per drawing, in a fixed order: the objects of a seed never change.
      const double phi = rng.uniform(-std::numbers::pi, std::numbers::pi);
      const double miss = rng.uniform(spec.miss_min, spec.miss_max);
      const double side = rng.unit() < 0.5 ? -1.0 : 1.0;
      const double speed = rng.uniform(spec.speed_min, spec.speed_max);
      const double height = rng.uniform(spec.height_min, spec.height_max);
      const double radius = rng.uniform(spec.radius_min, spec.radius_max);
      const double start = rng.uniform(spec.start_min, spec.start_max);

      const Line line = line_from(detection_radius, phi, miss, side);
      const Eigen::Vector2d p0 = line.p0, dir = line.dir;
      const double chord = line.chord;
      const bool clear =
          spec.station_clearance <= 0.0 ||
          std::all_of(spec.stations.begin(), spec.stations.end(), [&](auto& s) {
            return control::segment_distance(s, p0, Eigen::Vector2d(p0 + chord * dir)).distance -
                       radius >=
                   spec.station_clearance;
          });
      if (!clear) continue;

      Cylinder c;
      c.id = first_id + i;
      c.p0 = p0;
      c.v = speed * dir;
      c.radius = radius;
      c.height = height;
      c.t_start = start;
      c.t_end = start + chord / speed;
      if (spec.motion) apply_motion(*spec.motion, spec, i, chord, c);
      out.push_back(std::move(c));
      break;
    }
  }
}

namespace {

// Independent streams of one run (derived_seed), so that the count's draw does not shift the
// objects'.
constexpr std::uint64_t kCountStream = 0, kObjectStream = 1;

double draw(RandomStream& rng, const model::Interval& i) {
  return rng.uniform(i.lower, i.upper);
}

int draw_count(const ObjectFamily& f, std::uint64_t seed) {
  RandomStream rng(derived_seed(seed, kCountStream));
  const int span = f.count_max - f.count_min + 1;
  return f.count_min + std::min(span - 1, static_cast<int>(rng.unit() * span));
}

// The crossing rule of [random], with the family's ranges.
RandomObjects crossing_spec(const ObjectFamily& f, const Scenario& sc, std::uint64_t seed,
                            int count, double height_offset) {
  RandomObjects g;
  g.seed = derived_seed(seed, kObjectStream);
  g.count = count;
  g.start_min = f.start.lower, g.start_max = f.start.upper;
  g.height_min = f.height.lower + height_offset, g.height_max = f.height.upper + height_offset;
  g.speed_min = f.speed.lower, g.speed_max = f.speed.upper;
  g.radius_min = f.radius.lower, g.radius_max = f.radius.upper;
  g.miss_min = f.miss.lower, g.miss_max = f.miss.upper;
  g.station_clearance = f.station_clearance;
  g.stations = {sc.task.pick.head<2>(), sc.task.place.head<2>()};
  g.motion = f.motion;
  return g;
}

Cylinder moving(int id, const Eigen::Vector2d& p0, const Eigen::Vector2d& v, double t0,
                double radius, double height, double r_detect) {
  Cylinder c;
  c.id = id;
  c.p0 = p0;
  c.v = v;
  c.t_start = t0;
  c.t_end = t0 + std::max(exit_time(p0, v, r_detect), 1e-3);
  c.radius = radius;
  c.height = height;
  return c;
}

void draw_crowd(const ObjectFamily& f, const Scenario& sc, std::uint64_t seed, int count,
                std::vector<Cylinder>& out) {
  RandomStream rng(derived_seed(seed, kObjectStream));
  const double phi = rng.uniform(-std::numbers::pi, std::numbers::pi);
  const double miss = draw(rng, f.miss);
  const double side = rng.unit() < 0.5 ? -1.0 : 1.0;
  const double speed = draw(rng, f.speed);
  const double start = draw(rng, f.start);
  const Line line = line_from(sc.detection_radius, phi, miss, side);
  for (int i = 0; i < count; ++i) {
    // Uniform over the disk: radius sqrt(u) spread.
    const double a = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double d = f.spread * std::sqrt(rng.unit());
    const double radius = draw(rng, f.radius), height = draw(rng, f.height);
    const Eigen::Vector2d p0 = line.p0 + d * Eigen::Vector2d(std::cos(a), std::sin(a));
    out.push_back(moving(i, p0, speed * line.dir, start, radius, height, sc.detection_radius));
  }
}

// The end effector's path over the first cycle's transfer, at the trajectory's samples.
std::vector<Eigen::Vector2d> transfer_path(const Scenario& sc) {
  const control::NominalTrajectory nominal(sc.arm, sc.task);
  std::vector<Eigen::Vector2d> path;
  // t = k dt, not a running sum: every point is at a sample, however many there are.
  for (long k = 0; static_cast<double>(k) * sc.arm.dt < nominal.cycle_duration(); ++k) {
    const double t = static_cast<double>(k) * sc.arm.dt;
    if (nominal.phase(t) == control::Phase::kTransfer)
      path.push_back(model::end_effector(sc.arm.links, nominal.x(t)).head<2>());
  }
  if (path.empty()) path.push_back(sc.task.pick.head<2>());
  return path;
}

void draw_standing(const ObjectFamily& f, const Scenario& sc, std::uint64_t seed, int count,
                   std::vector<Cylinder>& out) {
  RandomStream rng(derived_seed(seed, kObjectStream));
  std::vector<Eigen::Vector2d> path;
  for (int i = 0; i < count; ++i) {
    const auto which =
        std::min(f.near.size() - 1,
                 static_cast<std::size_t>(rng.unit() * static_cast<double>(f.near.size())));
    const double along = rng.unit();
    const double a = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double radius = draw(rng, f.radius), height = draw(rng, f.height);
    const double gap = draw(rng, f.distance), start = draw(rng, f.start);
    const double duration = draw(rng, f.duration);
    Eigen::Vector2d at = sc.task.pick.head<2>();
    switch (f.near[which]) {
      case StandingNear::kPick:
        break;
      case StandingNear::kPlace:
        at = sc.task.place.head<2>();
        break;
      case StandingNear::kPath:
        if (path.empty()) path = transfer_path(sc);
        at = path[std::min(path.size() - 1,
                           static_cast<std::size_t>(along * static_cast<double>(path.size())))];
        break;
    }
    Cylinder c;
    c.id = i;
    c.p0 = at + (gap + radius) * Eigen::Vector2d(std::cos(a), std::sin(a));
    c.radius = radius;
    c.height = height;
    c.t_start = start;
    c.t_end = start + duration;
    out.push_back(c);
  }
}

void draw_late(const ObjectFamily& f, const Scenario& sc, std::uint64_t seed, int count,
               std::vector<Cylinder>& out) {
  RandomStream rng(derived_seed(seed, kObjectStream));
  for (int i = 0; i < count; ++i) {
    const double r = draw(rng, f.appear_radius);
    const double phi = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double miss = std::min(draw(rng, f.miss), r);
    const double side = rng.unit() < 0.5 ? -1.0 : 1.0;
    const double speed = draw(rng, f.speed), start = draw(rng, f.start);
    const double radius = draw(rng, f.radius), height = draw(rng, f.height);
    const Line line = line_from(r, phi, miss, side);
    out.push_back(moving(i, line.p0, speed * line.dir, start, radius, height, sc.detection_radius));
  }
}

// The times at which `phase` begins in the nominal trajectory, every cycle.
std::vector<double> phase_starts(const Scenario& sc, control::Phase phase) {
  const control::NominalTrajectory nominal(sc.arm, sc.task);
  std::vector<double> starts;
  bool in = false;
  for (long k = 0; static_cast<double>(k) * sc.arm.dt <= nominal.duration(); ++k) {
    const double t = static_cast<double>(k) * sc.arm.dt;  // at a sample, as the run's times are
    const bool now = nominal.phase(t) == phase;
    if (now && !in) starts.push_back(t);
    in = now;
  }
  return starts;
}

void draw_phased(const ObjectFamily& f, const Scenario& sc, std::uint64_t seed, int count,
                 std::vector<Cylinder>& out) {
  const std::vector<double> starts = phase_starts(sc, f.phase);
  if (starts.empty())
    throw std::invalid_argument(
        fmt::format("the task has no {} phase", control::phase_name(f.phase)));
  RandomStream rng(derived_seed(seed, kObjectStream));
  const double r_detect = sc.detection_radius;
  for (int i = 0; i < count; ++i) {
    const double at =
        starts[std::min(starts.size() - 1, static_cast<std::size_t>(
                                               rng.unit() * static_cast<double>(starts.size())))] +
        draw(rng, f.offset);
    const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double miss = draw(rng, f.miss);
    const double side = rng.unit() < 0.5 ? -1.0 : 1.0;
    const double speed = draw(rng, f.speed);
    const double radius = draw(rng, f.radius), height = draw(rng, f.height);
    // Closest to the base at time `at`, at distance miss: it entered the circle half a chord
    // earlier, or is already inside at t = 0.
    const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d closest = side * miss * Eigen::Vector2d(-dir.y(), dir.x());
    const double half = std::sqrt(std::max(0.0, r_detect * r_detect - miss * miss)) / speed;
    const double t0 = std::max(0.0, at - half);
    const Eigen::Vector2d p0 = closest - speed * dir * (at - t0);
    out.push_back(moving(i, p0, speed * dir, t0, radius, height, r_detect));
  }
}

}  // namespace

double tall_threshold(const config::ArmConfig& arm) {
  const control::RmpcSettings settings;
  return control::arm_envelope(arm).lift_limit - settings.lift_reserve - settings.height_margin -
         arm.delta_z;
}

std::vector<Cylinder> draw_family(const ObjectFamily& f, const Scenario& sc, std::uint64_t seed) {
  std::vector<Cylinder> out;
  const int count = draw_count(f, seed);
  switch (f.kind) {
    case FamilyKind::kCrossing:
      draw_objects(crossing_spec(f, sc, seed, count, 0.0), sc.detection_radius, 0, out);
      break;
    case FamilyKind::kTall:
      draw_objects(crossing_spec(f, sc, seed, count, tall_threshold(sc.arm)), sc.detection_radius,
                   0, out);
      break;
    case FamilyKind::kCrowd:
      draw_crowd(f, sc, seed, count, out);
      break;
    case FamilyKind::kStanding:
      if (f.near.empty()) throw std::invalid_argument("a standing family needs a place (near)");
      draw_standing(f, sc, seed, count, out);
      break;
    case FamilyKind::kLate:
      draw_late(f, sc, seed, count, out);
      break;
    case FamilyKind::kPhased:
      draw_phased(f, sc, seed, count, out);
      break;
  }
  return out;
}

}  // namespace rmpc::sim
