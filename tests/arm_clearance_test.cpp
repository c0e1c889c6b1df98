#include "rmpc/sim/arm_clearance.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using rmpc::sim::ArmClearance;
using rmpc::sim::horizontal_distance;
using rmpc::sim::point_cylinder_distance;
using rmpc::sim::segment_cylinder_distance;
using V3 = Eigen::Vector3d;
using V2 = Eigen::Vector2d;

namespace {

const V2 kAxis(2.0, 1.0);
constexpr double kRadius = 0.3;
constexpr double kHeight = 3.0;

double distance(const V3& a, const V3& b) {
  return segment_cylinder_distance(a, b, kAxis, kRadius, kHeight);
}

// The minimum over many points of the segment: an upper bound on the exact distance, and close.
double sampled(const V3& a, const V3& b, int n = 4000) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
    best = std::min(best, point_cylinder_distance(a + (b - a) * (static_cast<double>(i) / n), kAxis,
                                                  kRadius, kHeight));
  return best;
}

// ArmPoints with P1 at the origin as the model gives them.
rmpc::model::ArmPoints<double> points(const V3& p2, const V3& p3, const V3& p4) {
  return {p2, p3, p4};
}

}  // namespace

TEST_CASE("point to solid cylinder") {
  CHECK(point_cylinder_distance(V3(2.0, 1.0, 1.0), kAxis, kRadius, kHeight) == 0.0);  // inside
  CHECK(point_cylinder_distance(V3(2.3, 1.0, 3.0), kAxis, kRadius, kHeight) == 0.0);  // on the rim
  CHECK(point_cylinder_distance(V3(3.0, 1.0, 1.5), kAxis, kRadius, kHeight) == Approx(0.7));
  CHECK(point_cylinder_distance(V3(2.1, 1.0, 4.0), kAxis, kRadius, kHeight) == Approx(1.0));
  CHECK(point_cylinder_distance(V3(2.0, 1.0, -0.5), kAxis, kRadius, kHeight) == Approx(0.5));
  // Beyond the rim, diagonally: a corner.
  CHECK(point_cylinder_distance(V3(2.0, 1.7, 3.3), kAxis, kRadius, kHeight) == Approx(0.5));
}

TEST_CASE("a segment above the cylinder: its lowest point over the top") {
  // Tilted, its low end over the top disc: distance z_low - height.
  CHECK(distance(V3(2.1, 1.0, 3.8), V3(2.5, 2.0, 5.0)) == Approx(0.8).margin(1e-9));
  // Horizontal across the top.
  CHECK(distance(V3(0.0, 1.0, 4.2), V3(4.0, 1.0, 4.2)) == Approx(1.2).margin(1e-9));
  // As a capsule of the arm: clearance = z_low - height - link_radius.
  const ArmClearance arm({2.5, 2.0, 1.0}, 0.1);
  const auto p = points(V3(0.0, 1.0, 4.2), V3(4.0, 1.0, 4.2), V3(4.0, 1.0, 4.5));
  CHECK(arm.clearance(p, kAxis, kRadius, kHeight) == Approx(4.2 - 3.0 - 0.1).margin(1e-9));
}

TEST_CASE("a segment beside the cylinder") {
  // Vertical, alongside within the height: distance d - r.
  CHECK(distance(V3(3.0, 1.0, 0.5), V3(3.0, 1.0, 2.5)) == Approx(0.7).margin(1e-9));
  // Parallel and vertical, reaching beyond the top and below the floor: still d - r.
  CHECK(distance(V3(2.0, 2.5, -1.0), V3(2.0, 2.5, 10.0)) == Approx(1.2).margin(1e-9));
  // Horizontal, passing the axis at 1 m.
  CHECK(distance(V3(-5.0, 2.0, 1.0), V3(5.0, 2.0, 1.0)) == Approx(0.7).margin(1e-9));
  // Vertical above the top, near the axis: the gap to the top.
  CHECK(distance(V3(2.1, 1.0, 4.0), V3(2.1, 1.0, 8.0)) == Approx(1.0).margin(1e-9));
}

TEST_CASE("a segment through the cylinder touches it") {
  CHECK(distance(V3(0.0, 1.0, 1.0), V3(4.0, 1.0, 2.0)) == 0.0);
  CHECK(distance(V3(2.0, 1.0, 10.0), V3(2.0, 1.0, 2.9)) == 0.0);  // into the top
  CHECK(distance(V3(2.0, 1.0, 1.0), V3(2.1, 1.0, 1.0)) == 0.0);   // wholly inside
  const ArmClearance arm({2.5, 2.0, 1.0}, 0.1);
  const auto p = points(V3(0.0, 0.0, 2.5), V3(2.0, 1.0, 2.0), V3(2.0, 1.0, 1.0));
  CHECK(arm.clearance(p, kAxis, kRadius, kHeight) <= 0.0);
  CHECK(arm.clearance(p, kAxis, kRadius, kHeight) == Approx(-0.1));
  // Grazing: a capsule whose surface just reaches the cylinder.
  const auto graze = points(V3(0.0, 0.0, 2.5), V3(0.0, 1.0, 2.5), V3(1.6, 1.0, 2.5));
  CHECK(arm.clearance(graze, kAxis, kRadius, kHeight) == Approx(0.0).margin(1e-9));
}

TEST_CASE("the minimum at an end point") {
  // Pointing away from the rim: the nearest point is the end, diagonally off the corner.
  CHECK(distance(V3(2.0, 1.7, 3.3), V3(2.0, 5.0, 6.0)) == Approx(0.5).margin(1e-9));
  CHECK(distance(V3(2.0, 5.0, 6.0), V3(2.0, 1.7, 3.3)) == Approx(0.5).margin(1e-9));
  // A degenerate segment is a point.
  CHECK(distance(V3(3.0, 1.0, 1.5), V3(3.0, 1.0, 1.5)) == Approx(0.7).margin(1e-12));
}

TEST_CASE("the search agrees with dense sampling on random segments") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> xy(-2.0, 6.0), z(-1.0, 6.0);
  for (int i = 0; i < 200; ++i) {
    const V3 a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
    const double exact = distance(a, b), approx = sampled(a, b);
    INFO("segment " << a.transpose() << " -> " << b.transpose());
    CHECK(exact <= approx + 1e-12);
    CHECK(exact >= approx - (b - a).norm() / 4000.0);  // within a sampling step
  }
}

TEST_CASE("the arm's clearance is the smallest of its three capsules") {
  const rmpc::model::LinkLengths links{2.5, 2.0, 1.0};
  const ArmClearance arm(links, 0.1);
  const rmpc::model::Joints<double> x(-0.3, 0.2, 0.4, 0.5);
  const auto p = rmpc::model::arm_points(links, x);
  const V3 base = V3::Zero();
  for (const V2& axis : {V2(2.0, 1.5), V2(0.5, 0.2), V2(-1.0, 3.0), V2(3.5, 2.0)}) {
    const double expected = std::min({segment_cylinder_distance(base, p.p2, axis, 0.3, 3.0),
                                      segment_cylinder_distance(p.p2, p.p3, axis, 0.3, 3.0),
                                      segment_cylinder_distance(p.p3, p.p4, axis, 0.3, 3.0)}) -
                            0.1;
    CHECK(arm.clearance(x, axis, 0.3, 3.0) == Approx(expected).margin(1e-12));
    rmpc::sim::Cylinder c;
    c.p0 = axis - 2.0 * V2(0.1, -0.2);
    c.v = V2(0.1, -0.2);
    c.radius = 0.3;
    c.height = 3.0;
    CHECK(arm.clearance(x, c, 2.0) == Approx(expected).margin(1e-12));
  }
}

TEST_CASE("a cutoff leaves the result exact below it and at least the cutoff above it") {
  const rmpc::model::LinkLengths links{2.5, 2.0, 1.0};
  const ArmClearance arm(links, 0.1);
  const auto p = rmpc::model::arm_points(links, rmpc::model::Joints<double>(-0.3, 0.2, 0.4, 0.5));
  for (const V2& axis : {V2(2.0, 1.5), V2(6.0, 4.0), V2(-3.0, 0.5)}) {
    const double exact = arm.clearance(p, axis, 0.3, 3.0);
    CHECK(arm.clearance(p, axis, 0.3, 3.0, exact + 0.01) == Approx(exact).margin(1e-12));
    CHECK(arm.clearance(p, axis, 0.3, 3.0, exact - 0.01) >= exact - 0.01);
    CHECK(arm.clearance(p, axis, 0.3, 3.0, exact - 0.01) <= exact + 1e-12);
  }
}

TEST_CASE("horizontal distance to an axis ignores height") {
  CHECK(horizontal_distance(V3(5.0, 5.0, 100.0), V2(2.0, 1.0)) == Approx(5.0));
}
