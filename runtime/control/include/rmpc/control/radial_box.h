// RadialBox: how far in about the base the arm can have pulled its links within a time from a
// measured pose, under the rate and joint bounds. The links lie in the arm's vertical plane, so
// each point's distance from the base axis is the absolute value of its signed radius along
// that plane (eqs. 1-3): r2 = -L1 sin(alpha), r3 = r2 + L2 cos(beta), r4 = r3 + L3 sin(gamma).
// Each joint reaches an interval of angles by then (its rate bounds times the time, within its
// joint bounds) independently of the others, so r2 and the two terms L2 cos(beta) and
// L3 sin(gamma) each range over an interval independently, and whether some reachable pose holds
// P2 and P3 within one radius and P4 within another is decided exactly by interval arithmetic.
// What whole-arm-rmpc's disks (R_in, R_out) may ask at a stage without being infeasible.
#pragma once

#include "rmpc/config/arm_config.h"

namespace rmpc::control {

struct RadialBox {
  model::Interval r2;  // P2's signed radius: -L1 sin(alpha) over the reachable alpha (m)
  model::Interval d3;  // P3 - P2 along the plane: L2 cos(beta) over the reachable beta (m)
  model::Interval d4;  // P4 - P3 along the plane: L3 sin(gamma) over the reachable gamma (m)

  // The box of the joint angles reachable from x within t seconds (t >= 0); a joint measured
  // outside its bounds reaches its nearest bound at best.
  static RadialBox reachable(const config::ArmConfig& arm, const model::Joints<double>& x,
                             double t);

  // Does some pose in the box hold P2 and P3 within r_in of the base axis and P4 within r_out?
  bool holds(double r_in, double r_out) const;
  // The least r_in that some pose in the box holds P2 and P3 within (m).
  double least_inner() const;
  // The least r_out that some pose in the box holding P2 and P3 within r_in holds P4 within
  // (m); infinity when no pose holds P2 and P3 within r_in.
  double least_outer(double r_in) const;
  // How far behind the base axis (at a negative signed radius, on the far side of theta) some
  // point of the links is for some pose in the box (m, >= 0): the footprint runs base-P2-P3-P4,
  // so the least of 0 and the three radii.
  double farthest_behind() const;
};

}  // namespace rmpc::control
