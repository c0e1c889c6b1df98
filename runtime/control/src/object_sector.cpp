#include "rmpc/control/object_sector.h"

#include <cmath>

namespace rmpc::control {
namespace {

constexpr double kPi = 3.141592653589793;

}  // namespace

ObjectSector ObjectSector::of(const Eigen::Vector2d& p, double grow, double extent) {
  ObjectSector s;
  s.bearing = std::atan2(p.y(), p.x());
  const double d = p.norm();
  if (grow >= d) {
    s.half = kPi;
    return s;
  }
  // The nearest point of the half-line to p is at distance d cos(a) along it for a turn a: within
  // reach at the tangent's angle asin(grow / d) when the stretch reaches the tangent point, else
  // as far as the stretch's end comes within reach: d^2 + extent^2 - 2 d extent cos(a) < grow^2.
  const double tangent = std::sqrt(d * d - grow * grow);
  if (extent >= tangent)
    s.half = std::asin(grow / d);
  else if (extent > d - grow)
    s.half = std::acos((d * d + extent * extent - grow * grow) / (2.0 * d * extent));
  return s;
}

double ObjectSector::ahead(double theta) const {
  return std::remainder(bearing - theta, 2.0 * kPi);
}

bool ObjectSector::holds(double theta) const {
  return std::abs(ahead(theta)) < half;
}

}  // namespace rmpc::control
