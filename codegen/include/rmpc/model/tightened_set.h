// TightenedSet: X_r = X (-) W', the Pontryagin difference of eq. (24), which for the reach disc
// and the floor reduces to eqs. (25)-(26): the radius shrinks by delta_r, and where an object
// of measured height h is predicted under the arm at stage k the floor z_min + w_z of that stage
// becomes h + delta_z, the worst height the error bound allows (Algorithm 1). Elsewhere the floor
// stays z_min, as in the reference problem. The slack eps_k of eq. (27) may lower it.
#pragma once

#include <algorithm>

#include "rmpc/model/disturbance_set.h"
#include "rmpc/model/feasible_set.h"

namespace rmpc::model {

struct TightenedSet {
  double reach_radius = 0.0;  // R_arm - delta_r
  double floor = 0.0;         // z_min, with no object below
  double ceiling = 0.0;       // z_max: W' has no component that lowers it
  double delta_z = 0.0;

  // The floor at a stage where an object of the given height is predicted below the arm.
  double floor_over(double object_height) const { return std::max(floor, object_height + delta_z); }
};

inline TightenedSet tighten(const FeasibleSet& x, const DisturbanceSetPrime& w) {
  return {x.reach_radius - w.delta_r, x.floor, x.ceiling, w.delta_z};
}

}  // namespace rmpc::model
