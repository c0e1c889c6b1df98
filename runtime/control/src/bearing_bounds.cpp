#include "rmpc/control/bearing_bounds.h"

#include <algorithm>

namespace rmpc::control {

int BearingBounds::make_reachable(std::span<double> lo, std::span<double> hi,
                                  double theta_now) const {
  int widened = 0;
  // The bearings the base can be at after the stages so far, within their bounds.
  double at_lo = joint.clamp(theta_now), at_hi = at_lo;
  for (std::size_t k = 0; k < lo.size(); ++k) {
    const double reach_lo = joint.clamp(at_lo + rate.lower * dt);
    const double reach_hi = joint.clamp(at_hi + rate.upper * dt);
    double& l = lo[k];
    double& h = hi[k];
    if (std::max(l, reach_lo) > std::min(h, reach_hi)) {
      // The bearing to widen to, `room` inside what the base reaches, and `room` about it.
      const double room = std::min(kRoom, 0.5 * (reach_hi - reach_lo));
      const double target = l <= h ? (h < reach_lo ? h : l) : 0.5 * (l + h);
      const double nearest = std::clamp(target, reach_lo + room, reach_hi - room);
      l = std::min(l, nearest - room);
      h = std::max(h, nearest + room);
      ++widened;
    }
    at_lo = std::max(l, reach_lo);
    at_hi = std::min(h, reach_hi);
  }
  return widened;
}

}  // namespace rmpc::control
