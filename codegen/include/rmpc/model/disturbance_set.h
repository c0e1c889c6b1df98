// DisturbanceSet: the bounded sensor errors W of eq. (20) on an object's measured speed and
// height, and W' of eqs. (21)-(22), the same bounds in the arm's space: the speed error over one
// sample becomes a radial displacement w_r = w_v dt.
#pragma once

namespace rmpc::model {

struct DisturbanceSetPrime {
  double delta_r = 0.0;  // |w_r| <= delta_r (m)
  double delta_v = 0.0;  // |w_v| <= delta_v (m/s)
  double delta_z = 0.0;  // |w_z| <= delta_z (m)
};

struct DisturbanceSet {
  double delta_v = 0.0;  // |w_v| <= delta_v (m/s)
  double delta_z = 0.0;  // |w_z| <= delta_z (m)

  DisturbanceSetPrime in_arm_space(double dt) const { return {delta_v * dt, delta_v, delta_z}; }
};

}  // namespace rmpc::model
