// Cylinder: a moving object of the scenario, a vertical cylinder standing on the floor and
// moving along p(t) = p0 + v (t - t_start) (Sec. IV-A), present from t_start until t_end.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace rmpc::sim {

struct Cylinder {
  int id = 0;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();  // axis position at t_start (m)
  Eigen::Vector2d v = Eigen::Vector2d::Zero();   // velocity on the floor (m/s)
  double radius = 0.3;                           // (m)
  double height = 2.0;                           // (m)
  double t_start = 0.0;                          // (s)
  double t_end = std::numeric_limits<double>::infinity();

  bool present(double t) const { return t >= t_start && t < t_end; }
  Eigen::Vector2d position(double t) const { return p0 + v * (t - t_start); }
};

}  // namespace rmpc::sim
