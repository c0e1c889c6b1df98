// BearingBounds: stage bounds on the base rotation that leave a reachable bearing stay as they
// are; ones that cross, or lie beyond what the base reaches, widen to the nearest reachable
// bearing with room about it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "rmpc/control/bearing_bounds.h"

namespace {

using rmpc::control::BearingBounds;
constexpr double kPi = 3.141592653589793;

const BearingBounds kBase{{-1.0, 1.0}, {-kPi, kPi}, 0.1};

// Is there a bearing sequence within the bounds, from theta_now, within the rates?
bool reachable(const std::vector<double>& lo, const std::vector<double>& hi, double theta_now) {
  double at_lo = theta_now, at_hi = theta_now;
  for (std::size_t k = 0; k < lo.size(); ++k) {
    at_lo = std::max({lo[k], at_lo - 0.1, -kPi});
    at_hi = std::min({hi[k], at_hi + 0.1, kPi});
    if (at_lo > at_hi) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("bounds the base can meet are left as they are") {
  std::vector<double> lo = {-0.05, -0.1, 0.0, -3.0}, hi = {0.3, 0.2, 0.25, 3.0};
  const auto lo0 = lo, hi0 = hi;
  CHECK(kBase.make_reachable(lo, hi, 0.0) == 0);
  CHECK(lo == lo0);
  CHECK(hi == hi0);
}

TEST_CASE("a bound beyond what the base reaches by its stage widens to the nearest bearing") {
  // An escape asking 0.5 rad of turn at the first stage, where the base turns 0.1 rad.
  std::vector<double> lo = {0.5, 0.5, 0.5}, hi = {kPi, kPi, kPi};
  CHECK(kBase.make_reachable(lo, hi, 0.0) == 3);
  CHECK(lo[0] == Approx(0.1 - 2.0 * BearingBounds::kRoom));
  CHECK(lo[1] == Approx(0.2 - 2.0 * BearingBounds::kRoom));
  CHECK(reachable(lo, hi, 0.0));
}

TEST_CASE("bounds of two sectors that cross widen about their middle, within reach") {
  // Turned away from one object up to 0.06, and from another down to 0.02: no bearing between.
  std::vector<double> lo = {0.06, 0.06, -kPi}, hi = {0.02, 0.02, kPi};
  CHECK(kBase.make_reachable(lo, hi, 0.0) == 2);
  for (int k = 0; k < 2; ++k) {
    CHECK(lo[k] == Approx(0.04 - BearingBounds::kRoom));
    CHECK(hi[k] == Approx(0.04 + BearingBounds::kRoom));
  }
  CHECK(reachable(lo, hi, 0.0));
}

TEST_CASE("a stage the stages before it cannot lead to widens, though it meets the rate alone") {
  // Stage 0 holds the base below -0.05; stage 1 asks for 0.2, which 0.2 s of turning from 0
  // would reach but not from -0.05.
  std::vector<double> lo = {-kPi, 0.2}, hi = {-0.05, kPi};
  CHECK(kBase.make_reachable(lo, hi, 0.0) == 1);
  CHECK(lo[0] == -kPi);
  CHECK(hi[0] == -0.05);
  CHECK(lo[1] < 0.05);
  CHECK(reachable(lo, hi, 0.0));
}
