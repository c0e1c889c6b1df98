// MotionSegment: a piece of an object's path on the floor with constant acceleration,
// p(t) = p + v (t - t0) + a (t - t0)^2 / 2 from t0 until the next segment's t0. Paths of
// waypoints, stochastic walkers, groups and the reactive objects' steps are all such pieces, so
// a position and a velocity are exact at any time, and the speed and acceleration bounds of a
// path can be checked piece by piece.
#pragma once

#include <Eigen/Core>

namespace rmpc::sim {

struct MotionSegment {
  double t0 = 0.0;                              // (s)
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // position at t0 (m)
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // velocity at t0 (m/s)
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // acceleration over the segment (m/s^2)

  Eigen::Vector2d position(double t) const {
    const double h = t - t0;
    return p + v * h + (0.5 * h * h) * a;
  }
  Eigen::Vector2d velocity(double t) const { return v + (t - t0) * a; }
};

}  // namespace rmpc::sim
