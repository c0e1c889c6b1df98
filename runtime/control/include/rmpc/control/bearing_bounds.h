// BearingBounds: whole-arm-rmpc's interval theta_lo_k <= theta_{k+1} <= theta_hi_k on the base
// rotation, made reachable. Each object's sector rule bounds the bearing at a stage on its own;
// two objects on either side of the arm, or an escape out of one sector against the edge of
// another, can leave a stage no bearing at all, or none the base can reach from where it is
// through the stages before under its rate and joint bounds. The base rotation is a joint of its
// own (no disk or floor depends on it), so what it can reach is an interval per stage, found
// forwards stage by stage.
#pragma once

#include <span>

#include "rmpc/model/interval.h"

namespace rmpc::control {

struct BearingBounds {
  model::Interval rate;                  // the base's rate bounds (rad/s)
  model::Interval joint;                 // its joint bounds (rad)
  double dt = 0.0;                       // one stage (s)
  static constexpr double kRoom = 0.01;  // (rad)

  // Widens the stages' bounds lo[k], hi[k] (k = 0.. for the bearing after stage k) where they
  // leave no bearing the base reaches from theta_now through the stages before: to the reachable
  // bearing nearest to them, or nearest to their middle where they cross, with kRoom (rad) about
  // it and inside what the base reaches, so that the interior point method is not left a single
  // bearing. Returns the number of stages widened. lo and hi are of one size.
  int make_reachable(std::span<double> lo, std::span<double> hi, double theta_now) const;
};

}  // namespace rmpc::control
