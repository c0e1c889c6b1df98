#include "rmpc/control/radial_box.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rmpc::control {
namespace {

using model::Interval;
constexpr double kPi = 3.141592653589793;

// The angles within the joint bounds that a joint at x reaches within t under its rate bounds.
Interval reached(const Interval& bounds, const Interval& rate, double x, double t) {
  return {bounds.clamp(x + rate.lower * t), bounds.clamp(x + rate.upper * t)};
}

// sin over an interval of angles: its end values, and 1 or -1 where the interval holds a peak.
Interval sin_image(const Interval& a) {
  if (a.width() >= 2.0 * kPi) return {-1.0, 1.0};
  const auto holds_peak = [&](double peak) {
    const double first = peak + 2.0 * kPi * std::ceil((a.lower - peak) / (2.0 * kPi));
    return first <= a.upper;
  };
  const double s_lo = std::sin(a.lower), s_hi = std::sin(a.upper);
  return {holds_peak(-0.5 * kPi) ? -1.0 : std::min(s_lo, s_hi),
          holds_peak(0.5 * kPi) ? 1.0 : std::max(s_lo, s_hi)};
}

Interval cos_image(const Interval& a) {
  return sin_image({a.lower + 0.5 * kPi, a.upper + 0.5 * kPi});
}

Interval scaled(const Interval& i, double factor) {  // factor * i, either sign
  return factor >= 0.0 ? Interval{factor * i.lower, factor * i.upper}
                       : Interval{factor * i.upper, factor * i.lower};
}

// The distance of 0 from an interval.
double distance_from_zero(const Interval& i) {
  return std::max({0.0, i.lower, -i.upper});
}

// The radii P3 can have with P2 and P3 both within r (lower > upper: none).
Interval inner_radii(const RadialBox& b, double r) {
  const double a_lo = std::max(b.r2.lower, -r), a_hi = std::min(b.r2.upper, r);
  if (a_lo > a_hi) return {1.0, -1.0};
  return {std::max(a_lo + b.d3.lower, -r), std::min(a_hi + b.d3.upper, r)};
}

}  // namespace

RadialBox RadialBox::reachable(const config::ArmConfig& arm, const model::Joints<double>& x,
                               double t) {
  const config::JointBounds &q = arm.joint_bounds, &u = arm.rate_bounds;
  const model::LinkLengths& l = arm.links;
  return {scaled(sin_image(reached(q.alpha, u.alpha, x[0], t)), -l.l1),
          scaled(cos_image(reached(q.beta, u.beta, x[1], t)), l.l2),
          scaled(sin_image(reached(q.gamma, u.gamma, x[2], t)), l.l3)};
}

bool RadialBox::holds(double r_in, double r_out) const {
  return least_outer(r_in) <= r_out;
}

double RadialBox::least_inner() const {
  // min over P2's radius a of max(|a|, the distance of P3's reachable radii a + d3 from 0): a
  // convex, piecewise linear function of a, least at an end of r2 or where two pieces cross.
  const auto worst = [&](double a) { return std::max({std::abs(a), a + d3.lower, -a - d3.upper}); };
  double best = std::numeric_limits<double>::infinity();
  for (const double a :
       {r2.lower, r2.upper, 0.0, -0.5 * d3.lower, -0.5 * d3.upper, -0.5 * (d3.lower + d3.upper)})
    best = std::min(best, worst(r2.clamp(a)));
  return best;
}

double RadialBox::least_outer(double r_in) const {
  const Interval p3 = inner_radii(*this, r_in);
  if (p3.lower > p3.upper) return std::numeric_limits<double>::infinity();
  return distance_from_zero({p3.lower + d4.lower, p3.upper + d4.upper});
}

double RadialBox::farthest_behind() const {
  const double p3 = r2.lower + d3.lower;
  return -std::min({0.0, r2.lower, p3, p3 + d4.lower});
}

}  // namespace rmpc::control
