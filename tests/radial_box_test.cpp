// RadialBox: the least radii the arm can pull its links into within a time, whether a pair of
// disks holds some reachable pose, and how far behind the base the links can be, against a fine
// grid over the same joint box.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "control_fixtures.h"
#include "rmpc/control/arm_envelope.h"
#include "rmpc/control/radial_box.h"
#include "rmpc/model/arm_kinematics.h"

namespace {

using rmpc::control::RadialBox;
using Joints = rmpc::model::Joints<double>;

// The joint box reachable from x within t, sampled on a grid of n values per joint.
struct Grid {
  Joints x;
  double t = 0.0;
  int n = 121;
  const rmpc::config::ArmConfig* arm_config = &rmpc::testing::default_arm();

  double at(int joint, int j) const {
    const auto& arm = *arm_config;
    const auto q = arm.joint_bounds.as_array()[static_cast<std::size_t>(joint)];
    const auto u = arm.rate_bounds.as_array()[static_cast<std::size_t>(joint)];
    const double lo = q.clamp(x[joint] + u.lower * t), hi = q.clamp(x[joint] + u.upper * t);
    return lo + (hi - lo) * j / (n - 1);
  }
  // The signed radii of P2, P3, P4 at grid point (a, b, g).
  std::array<double, 3> radii(int a, int b, int g) const {
    const auto& l = arm_config->links;
    const double r2 = -l.l1 * std::sin(at(0, a));
    const double r3 = r2 + l.l2 * std::cos(at(1, b));
    return {r2, r3, r3 + l.l3 * std::sin(at(2, g))};
  }
};

// The largest change of a signed radius between neighbouring grid points (m): a bound on how far
// the grid's least values can lie above the box's.
double grid_step(const Grid& g) {
  const auto& l = g.arm_config->links;
  const double step = [&] {
    double s = 0.0;
    for (int j = 0; j < 3; ++j) s = std::max(s, std::abs(g.at(j, 1) - g.at(j, 0)));
    return s;
  }();
  return (l.l1 + l.l2 + l.l3) * step;
}

Joints random_pose(std::mt19937& rng,
                   const rmpc::config::ArmConfig& arm = rmpc::testing::default_arm()) {
  const auto& b = arm.joint_bounds;
  auto in = [&](const rmpc::model::Interval& i) {
    return std::uniform_real_distribution<double>(i.lower, i.upper)(rng);
  };
  return Joints(in(b.alpha), in(b.beta), in(b.gamma), in(b.theta));
}

}  // namespace

TEST_CASE("with no time, the box is the measured pose") {
  const auto& arm = rmpc::testing::default_arm();
  const Joints x(0.3, -0.6, 0.4, 1.0);
  const rmpc::model::ArmPoints<double> p = rmpc::model::arm_points<double>(arm.links, x);
  const double in = std::max(p.p2.head<2>().norm(), p.p3.head<2>().norm());
  const double out = p.p4.head<2>().norm();
  const RadialBox box = RadialBox::reachable(arm, x, 0.0);
  CHECK(box.least_inner() == Approx(in).margin(1e-12));
  CHECK(box.least_outer(in) == Approx(out).margin(1e-12));
  CHECK(box.holds(in + 1e-9, out + 1e-9));
  CHECK_FALSE(box.holds(in - 1e-3, 10.0));
  CHECK_FALSE(box.holds(in + 1e-9, out - 1e-3));
}

TEST_CASE("the least radii and the disks held agree with a fine grid over the reachable box") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    Grid g;
    g.x = random_pose(rng);
    g.t = std::uniform_real_distribution<double>(0.05, 2.5)(rng);
    g.n = 61;
    INFO("trial " << trial << ", x = " << g.x.transpose() << ", t = " << g.t);
    const RadialBox box = RadialBox::reachable(rmpc::testing::default_arm(), g.x, g.t);
    const double slack = grid_step(g);

    double least_in = std::numeric_limits<double>::infinity();
    for (int a = 0; a < g.n; ++a)
      for (int b = 0; b < g.n; ++b) {
        const auto r = g.radii(a, b, 0);
        least_in = std::min(least_in, std::max(std::abs(r[0]), std::abs(r[1])));
      }
    // The grid's least lies on the box, so never below the exact one; and no more than a step
    // above it.
    CHECK(box.least_inner() <= least_in + 1e-12);
    CHECK(box.least_inner() >= least_in - slack);

    // A pair of disks: the grid finds a pose within them shrunk by a step only if the box holds
    // them; the box holds them only if the grid finds one within them grown by a step.
    const double r_in = box.least_inner() + std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const double r_out = std::uniform_real_distribution<double>(0.0, 3.0)(rng);
    bool grid_tight = false, grid_loose = false;
    for (int a = 0; a < g.n; ++a)
      for (int b = 0; b < g.n; ++b)
        for (int c = 0; c < g.n; ++c) {
          const auto r = g.radii(a, b, c);
          const double in = std::max(std::abs(r[0]), std::abs(r[1])), out = std::abs(r[2]);
          grid_tight = grid_tight || (in <= r_in - slack && out <= r_out - slack);
          grid_loose = grid_loose || (in <= r_in + slack && out <= r_out + slack);
        }
    if (grid_tight) CHECK(box.holds(r_in, r_out));
    if (box.holds(r_in, r_out)) CHECK(grid_loose);
    CHECK(box.holds(r_in, box.least_outer(r_in)));
    CHECK_FALSE(box.holds(r_in, box.least_outer(r_in) - 1e-6));
  }
}

TEST_CASE("the box grows with time, and in the end holds the arm's smallest retraction") {
  const auto& arm = rmpc::testing::default_arm();
  const Joints x(-0.8, -1.0, 0.2, 0.0);  // reaching out
  double last = std::numeric_limits<double>::infinity();
  for (double t = 0.0; t <= 6.0; t += 0.25) {
    const double least = RadialBox::reachable(arm, x, t).least_inner();
    CHECK(least <= last + 1e-12);
    last = least;
  }
  // Given time to reach every joint bound, the box holds whatever the envelope's grid finds.
  const double r = rmpc::control::arm_envelope(arm).retract_radius;
  CHECK(RadialBox::reachable(arm, x, 10.0).holds(r, r));
}

TEST_CASE("the retraction the rate bounds allow is slower near full retraction than far from it") {
  // From the extended arm, half a second pulls P2 and P3 in by more than the controller's
  // nominal retract speed of 0.8 m/s; close to the smallest radius, much less.
  const auto& arm = rmpc::testing::default_arm();
  const Joints out(-0.8, -1.0, 0.2, 0.0);
  const double in_now = RadialBox::reachable(arm, out, 0.0).least_inner();
  CHECK(in_now - RadialBox::reachable(arm, out, 0.5).least_inner() > 0.4);
  const Joints tucked(0.33, -0.62, 0.0, 0.0);
  const double tucked_now = RadialBox::reachable(arm, tucked, 0.0).least_inner();
  CHECK(tucked_now - RadialBox::reachable(arm, tucked, 2.0).least_inner() < 0.5 * 0.8 * 2.0);
}

TEST_CASE("how far behind the base the links can be agrees with a fine grid over the box") {
  // The default arm leans back only by L1 (cos(beta) > 0 and sin(gamma) >= 0 within its
  // bounds); with beta past pi/2 and gamma below 0, P3 and P4 can lie behind P2 as well.
  rmpc::config::ArmConfig bent = rmpc::testing::default_arm();
  bent.joint_bounds.beta = {-1.2, 2.6};
  bent.joint_bounds.gamma = {-0.6, 3.1};
  std::mt19937 rng(5);
  const rmpc::config::ArmConfig* const arms[] = {&rmpc::testing::default_arm(), &bent};
  for (const rmpc::config::ArmConfig* arm : arms)
    for (int trial = 0; trial < 30; ++trial) {
      Grid g;
      g.arm_config = arm;
      g.x = random_pose(rng, *arm);
      g.t = std::uniform_real_distribution<double>(0.0, 2.5)(rng);
      g.n = 41;
      INFO((arm == &bent ? "bent" : "default")
           << " arm, trial " << trial << ", x = " << g.x.transpose() << ", t = " << g.t);
      const double behind = RadialBox::reachable(*arm, g.x, g.t).farthest_behind();
      double grid_behind = 0.0;
      for (int a = 0; a < g.n; ++a)
        for (int b = 0; b < g.n; ++b)
          for (int c = 0; c < g.n; ++c) {
            const auto r = g.radii(a, b, c);
            grid_behind = std::max({grid_behind, -r[0], -r[1], -r[2]});
          }
      CHECK(behind >= grid_behind - 1e-12);
      CHECK(behind <= grid_behind + grid_step(g));
    }
  // Leaning L1 back from upright: L1 sin(alpha) behind the base, none leaning forward.
  const auto& arm = rmpc::testing::default_arm();
  CHECK(RadialBox::reachable(arm, Joints(0.2, 0.66, 0.0, 0.0), 0.0).farthest_behind() ==
        Approx(arm.links.l1 * std::sin(0.2)));
  CHECK(RadialBox::reachable(arm, Joints(-0.68, 0.3, 0.0, 0.0), 0.5).farthest_behind() == 0.0);
  CHECK(RadialBox::reachable(arm, Joints(-0.68, 0.3, 0.0, 0.0), 1.2).farthest_behind() ==
        Approx(arm.links.l1 * std::sin(-0.68 + 0.8 * 1.2)));
}
