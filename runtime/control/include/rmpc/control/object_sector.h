// ObjectSector: the base rotations at which a stretch of the arm's vertical plane, from the base
// axis out to an extent, comes within an object's grown radius of its axis. The links lie in
// the plane along theta where their signed radii (RadialBox) are positive, and along theta + pi,
// behind the base, where they are negative: the stretch behind the base at theta is the stretch
// in front at theta + pi, so an object at p seen from behind is the object at -p seen along
// theta. With the whole half-line (the links' full reach), the sector is the paper's: half-width
// asin(grow / |p|); a shorter stretch, out to `extent`, reaches a narrower sector, and none when
// it ends inside the object's inner edge |p| - grow.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace rmpc::control {

struct ObjectSector {
  double bearing = 0.0;  // the object's bearing from the base axis (rad), in [-pi, pi]
  double half = 0.0;     // the sector's half-width (rad): 0 for none, pi for every rotation

  // The sector of an object's axis at p (horizontal, from the base axis) with reach `grow`
  // (m, > 0) for the stretch of the half-line from the base out to `extent` (m, >= 0; infinity:
  // all of it). Every rotation's stretch touches an object whose reach covers the base axis.
  static ObjectSector of(const Eigen::Vector2d& p, double grow,
                         double extent = std::numeric_limits<double>::infinity());

  bool empty() const { return half <= 0.0; }
  // The signed turn from the rotation theta to the object's bearing, in [-pi, pi] (rad).
  double ahead(double theta) const;
  // Does the stretch at rotation theta come within the object's reach? |ahead(theta)| < half.
  bool holds(double theta) const;
};

}  // namespace rmpc::control
