#include "rmpc/sim/motion_paths.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rmpc/control/arm_footprint.h"
#include "rmpc/sim/random_stream.h"

namespace rmpc::sim {
namespace {

// Appends a segment from the end of the path (or `start` at t) with acceleration a for h seconds
// ending at the returned time.
double append(std::vector<MotionSegment>& path, double t, const Eigen::Vector2d& p,
              const Eigen::Vector2d& v, const Eigen::Vector2d& a, double h) {
  path.push_back(MotionSegment{t, p, v, a});
  return t + h;
}

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Vector2d clipped(const Eigen::Vector2d& v, double bound) {
  const double n = v.norm();
  return n > bound ? Eigen::Vector2d(v * (bound / n)) : v;
}

}  // namespace

std::vector<MotionSegment> waypoint_path(const Eigen::Vector2d& start, double t_start,
                                         std::span<const Waypoint> waypoints, double a_max) {
  std::vector<MotionSegment> path;
  double t = t_start;
  Eigen::Vector2d p = start;
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  for (const Waypoint& w : waypoints) {
    const Eigen::Vector2d leg = w.point - p;
    const double length = leg.norm();
    if (length > 0.0) {
      const Eigen::Vector2d dir = leg / length;
      // Trapezoidal speed: up at a_max, cruise, down at a_max; triangular on a short leg.
      const double peak = std::min(w.speed, std::sqrt(length * a_max));
      const double ramp = peak / a_max, ramp_length = 0.5 * peak * ramp;
      const double cruise = (length - 2.0 * ramp_length) / peak;
      t = append(path, t, p, zero, a_max * dir, ramp);
      const Eigen::Vector2d cruise_start = p + ramp_length * dir;
      if (cruise > 0.0) t = append(path, t, cruise_start, peak * dir, zero, cruise);
      t = append(path, t, w.point - ramp_length * dir, peak * dir, -a_max * dir, ramp);
    }
    p = w.point;
    if (w.pause > 0.0) t = append(path, t, p, zero, zero, w.pause);
  }
  append(path, t, p, zero, zero, 0.0);  // stands at the last waypoint
  return path;
}

std::vector<MotionSegment> walker_path(const Eigen::Vector2d& start, double t_start, double until,
                                       const WalkerMotion& walker, double top_speed, double a_max,
                                       std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<MotionSegment> path;
  const double h = walker.step;
  const auto steps = static_cast<std::size_t>(std::max(1.0, std::ceil((until - t_start) / h)));
  path.reserve(steps);
  Eigen::Vector2d p = start, v = clipped(walker.mean_velocity, top_speed);
  for (std::size_t j = 0; j < steps; ++j) {
    const double r = walker.wander * std::sqrt(rng.unit());
    const double angle = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const Eigen::Vector2d noise(r * std::cos(angle), r * std::sin(angle));
    Eigen::Vector2d a = clipped(walker.reversion * (walker.mean_velocity - v) + noise, a_max);
    // The projection onto the speed disc moves the step's end no farther from v, so the
    // acceleration stays within a_max.
    const Eigen::Vector2d v_end = clipped(v + h * a, top_speed);
    a = (v_end - v) / h;
    const double t = t_start + static_cast<double>(j) * h;
    path.push_back(MotionSegment{t, p, v, a});
    p = path.back().position(t + h);
    v = v_end;
  }
  return path;
}

std::vector<Cylinder> group_members(const Cylinder& leader, std::span<const Waypoint> waypoints,
                                    const GroupFormation& f) {
  std::vector<Cylinder> out;
  const double a_max = leader.top_acceleration;
  const Eigen::Vector2d first = waypoints.front().point - leader.p0;
  const Eigen::Vector2d dir =
      first.norm() > 0.0 ? Eigen::Vector2d(first.normalized()) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d across(-dir.y(), dir.x());
  const double half = 0.5 * static_cast<double>(f.members - 1);
  for (int j = 0; j < f.members; ++j) {
    Cylinder c = leader;
    c.id = leader.id + j;
    const double rank = static_cast<double>(j) - half;
    if (f.in_file) {
      c.t_start += static_cast<double>(j) * f.spacing / waypoints.front().speed;
    } else {
      c.p0 += rank * f.spacing * across;
    }
    std::vector<Waypoint> shifted(waypoints.begin(), waypoints.end());
    for (Waypoint& w : shifted) w.point += c.p0 - leader.p0;
    c.path = waypoint_path(c.p0, c.t_start, shifted, a_max);
    const double angle = half > 0.0 ? f.split_angle * rank / half : 0.0;
    if (std::isfinite(f.split_time) && f.split_time > c.t_start && angle != 0.0) {
      const double ts = f.split_time;
      const Eigen::Vector2d p = c.position(ts), v = c.velocity(ts), v_new = rotated(v, angle);
      const double turn = (v_new - v).norm() / a_max;
      // Cut the path at the split, then turn at a_max and walk on straight.
      std::erase_if(c.path, [ts](const MotionSegment& s) { return s.t0 >= ts; });
      if (turn > 0.0) c.path.push_back(MotionSegment{ts, p, v, (v_new - v) / turn});
      const double te = ts + turn;
      c.path.push_back(
          MotionSegment{te, c.path.empty() ? p : c.position(te), v_new, Eigen::Vector2d::Zero()});
    }
    out.push_back(std::move(c));
  }
  return out;
}

void step_reaction(Cylinder& c, double t, double dt, const model::ArmPoints<double>& arm) {
  const Eigen::Vector2d p = c.position(t), v = c.velocity(t);
  const control::FootprintDistance near = control::footprint_distance(arm, p);
  const double gap = near.distance - c.radius;
  Eigen::Vector2d wanted = c.reaction.walk;
  const Eigen::Vector2d off = p - near.nearest;
  const Eigen::Vector2d away =
      off.norm() > 0.0 ? Eigen::Vector2d(off.normalized()) : Eigen::Vector2d(p.normalized());
  if (c.reaction.kind == ReactionKind::kKeepAway) {
    if (gap < c.reaction.distance) wanted = c.top_speed * away;
  } else {
    // The fastest speed s at this sample's end from which braking at a_max still stops it at
    // the distance: (u + s) dt / 2 over the sample (u its speed toward the arm now) plus
    // s^2 / (2 a_max) after it must fit in what is left.
    const double left = std::max(0.0, gap - c.reaction.distance), a = c.top_acceleration;
    const double u = std::max(0.0, -v.dot(away));
    const double disc = 0.25 * dt * dt - 2.0 * (0.5 * u * dt - left) / a;
    const double s = disc > 0.0 ? std::max(0.0, a * (std::sqrt(disc) - 0.5 * dt)) : 0.0;
    wanted = -std::min(c.top_speed, s) * away;
  }
  const Eigen::Vector2d v_next =
      clipped(v + clipped(wanted - v, c.top_acceleration * dt), c.top_speed);
  // The change is spread over the sample as a constant acceleration (within a_max), so the
  // object's reach from any moment is that of a bounded acceleration, as predicted.
  while (c.path.size() > 1 && c.path.back().t0 >= t) c.path.pop_back();
  c.path.push_back(MotionSegment{t, p, v, (v_next - v) / dt});
}

double path_top_speed(std::span<const MotionSegment> path, double t_end) {
  double top = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    top = std::max(top, path[i].v.norm());
    const double end = i + 1 < path.size() ? path[i + 1].t0 : t_end;
    if (std::isfinite(end)) top = std::max(top, path[i].velocity(end).norm());
  }
  return top;
}

double path_top_acceleration(std::span<const MotionSegment> path) {
  double top = 0.0;
  for (const MotionSegment& s : path) top = std::max(top, s.a.norm());
  return top;
}

}  // namespace rmpc::sim
