// ObjectSector: the rotations at which a stretch of the arm's plane from the base comes within an
// object's reach, against the distance from the object's axis to that stretch at every rotation
// of a fine grid; the paper's sector for the whole half-line; and the stretch behind the base as
// the object at -p.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "rmpc/control/arm_footprint.h"
#include "rmpc/control/object_sector.h"

namespace {

using rmpc::control::ObjectSector;
constexpr double kPi = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The distance from p to the stretch of the half-line at rotation theta out to extent (m).
double stretch_distance(const Eigen::Vector2d& p, double theta, double extent) {
  const Eigen::Vector2d end = extent * Eigen::Vector2d(std::cos(theta), std::sin(theta));
  return rmpc::control::segment_distance(p, Eigen::Vector2d::Zero(), end).distance;
}

}  // namespace

TEST_CASE("the whole half-line's sector is the paper's, and every rotation over the base") {
  const Eigen::Vector2d p(-1.0, 2.0);
  const ObjectSector s = ObjectSector::of(p, 0.8);
  CHECK(s.bearing == Approx(std::atan2(2.0, -1.0)));
  CHECK(s.half == Approx(std::asin(0.8 / std::sqrt(5.0))));
  CHECK(s.holds(s.bearing + 0.99 * s.half));
  CHECK_FALSE(s.holds(s.bearing - 1.01 * s.half));
  // A stretch out past the tangent point reaches the same sector.
  CHECK(ObjectSector::of(p, 0.8, 2.1).half == Approx(s.half));
  const ObjectSector over = ObjectSector::of(Eigen::Vector2d(0.3, 0.1), 0.5, 0.0);
  CHECK(over.half == Approx(kPi));
  for (double theta = -kPi; theta <= kPi; theta += 0.1) CHECK(over.holds(theta));
}

TEST_CASE("a stretch ending inside the object's inner edge has no sector") {
  const Eigen::Vector2d p(0.0, -1.2);
  CHECK(ObjectSector::of(p, 0.5, 0.69).empty());
  CHECK(ObjectSector::of(p, 0.5, 0.0).empty());
  CHECK_FALSE(ObjectSector::of(p, 0.5, 0.71).empty());
  CHECK(ObjectSector::of(p, 0.5, 0.71).half < 0.15);  // a sliver at the end
}

TEST_CASE("a rotation is in the sector exactly when its stretch comes within the object's reach") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0, narrowed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double d = 0.2 + 4.0 * unit(rng), phi = kPi * (2.0 * unit(rng) - 1.0);
    const Eigen::Vector2d p = d * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const double grow = 0.1 + 1.5 * unit(rng);
    const double extent = trial % 10 == 0 ? kInf : 5.0 * unit(rng);
    const ObjectSector s = ObjectSector::of(p, grow, extent);
    if (!s.empty() && s.half < kPi && s.half < ObjectSector::of(p, grow).half - 1e-6) ++narrowed;
    for (int j = 0; j < 720; ++j) {
      const double theta = -kPi + 2.0 * kPi * j / 720.0;
      const double gap = stretch_distance(p, theta, std::min(extent, 10.0)) - grow;
      if (std::abs(gap) < 1e-9) continue;  // on the sector's edge
      INFO("trial " << trial << ": p = " << p.transpose() << ", grow " << grow << ", extent "
                    << extent << ", theta " << theta << ", gap " << gap);
      CHECK(s.holds(theta) == (gap < 0.0));
      inside += gap < 0.0;
    }
  }
  CHECK(inside > 1000);  // the trials do meet both answers
  CHECK(narrowed > 10);  // and stretches shorter than the tangent point
}

TEST_CASE("the stretch behind the base at theta is the object at -p seen along theta") {
  // The links behind the base lie along theta + pi.
  const Eigen::Vector2d p(-1.04, 0.26);
  const double grow = 0.8, extent = 0.5;
  const ObjectSector behind = ObjectSector::of(-p, grow, extent);
  REQUIRE_FALSE(behind.empty());
  for (int j = 0; j < 360; ++j) {
    const double theta = -kPi + 2.0 * kPi * j / 360.0;
    const double gap = stretch_distance(p, theta + kPi, extent) - grow;
    if (std::abs(gap) < 1e-9) continue;
    INFO("theta " << theta);
    CHECK(behind.holds(theta) == (gap < 0.0));
  }
  // Facing the pick's side (theta near 0), the far side of the plane points at the object.
  CHECK(behind.holds(-0.2));
  CHECK_FALSE(ObjectSector::of(p, grow, extent).holds(-0.2));
}
