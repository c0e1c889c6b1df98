// Cylinder: a moving object of the scenario, a vertical cylinder standing on the floor, present
// from t_start until t_end. Without a path it moves along p(t) = p0 + v (t - t_start)
// (Sec. IV-A); with one, along its segments (MotionSegment: waypoints, a stochastic walker, a
// group's member, a cart), and a reactive object (ObjectReaction) has its path extended by the
// simulator sample by sample. A path's object keeps within its declared top speed and top
// acceleration; the straight line's are its speed and 0.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "rmpc/sim/motion_segment.h"
#include "rmpc/sim/object_reaction.h"
#include "rmpc/sim/walker_motion.h"

namespace rmpc::sim {

struct Cylinder {
  int id = 0;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();  // axis position at t_start (m)
  Eigen::Vector2d v = Eigen::Vector2d::Zero();   // velocity on the floor (m/s), without a path
  double radius = 0.3;                           // (m)
  double height = 2.0;                           // (m)
  double t_start = 0.0;                          // (s)
  double t_end = std::numeric_limits<double>::infinity();
  std::vector<MotionSegment> path;  // in time order from t_start; empty: the straight line
  double top_speed = 0.0;           // the path's declared bounds (m/s, m/s^2)
  double top_acceleration = 0.0;
  ObjectReaction reaction;
  std::optional<WalkerMotion> walker;  // how its path is drawn (anew for another seed)

  bool present(double t) const { return t >= t_start && t < t_end; }
  bool reactive() const { return reaction.kind != ReactionKind::kNone; }
  Eigen::Vector2d position(double t) const {
    return path.empty() ? Eigen::Vector2d(p0 + v * (t - t_start)) : segment(t).position(t);
  }
  Eigen::Vector2d velocity(double t) const { return path.empty() ? v : segment(t).velocity(t); }
  double speed_bound() const { return path.empty() ? v.norm() : top_speed; }
  double acceleration_bound() const { return path.empty() ? 0.0 : top_acceleration; }

  // The segment holding t (the first one before it, the last one after it).
  const MotionSegment& segment(double t) const {
    const auto after = std::upper_bound(path.begin(), path.end(), t,
                                        [](double x, const MotionSegment& s) { return x < s.t0; });
    return after == path.begin() ? path.front() : *(after - 1);
  }
};

}  // namespace rmpc::sim
