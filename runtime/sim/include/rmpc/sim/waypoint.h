// Waypoint: a corner of an object's path of waypoints (or a cart's aisle): the leg to it is
// walked at `speed`, the object stopping there (the corner is a stop-turn at the path's
// acceleration bound) and standing for `pause` seconds before the next leg.
#pragma once

#include <Eigen/Core>

namespace rmpc::sim {

struct Waypoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // (m)
  double speed = 1.0;                               // on the leg to it (m/s)
  double pause = 0.0;                               // standing there (s)
};

}  // namespace rmpc::sim
