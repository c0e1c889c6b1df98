// SsmParameters: the speed-and-separation baseline of the paper (eqs. 28-30, after Zeng et al.
// 2013): by the horizontal distance d between the end effector and an object, full speed beyond
// R2, reduced speed and a repulsive term between R3 and R2, a stop inside R3.
#pragma once

namespace rmpc::control {

struct SsmParameters {
  double r2 = 3.0;              // outer radius of the active region (m)
  double r3 = 1.5;              // radius of the critical region (m), < r2
  double slow_factor = 0.4;     // v_adjusted / v_nominal in the active region
  double repulsive_gain = 0.5;  // k of eq. (29) (m^3/s^2 scaled to rad/s of the base)
  // Each object predicted to now from its track (ObjectTracker); false: from its latest
  // measurement alone (the paper's).
  bool track_objects = true;
};

}  // namespace rmpc::control
