// ArmEnvelope: how high and how tucked in the arm can be within its joint bounds, which decides
// what the RMPC can do about an object: fly link L3 over it (lift_limit) or pull every link in
// from it (retract_radius), and when nothing helps (a protective stop).
#pragma once

#include "rmpc/config/arm_config.h"

namespace rmpc::control {

struct ArmEnvelope {
  double lift_limit = 0.0;      // the highest P3 can be (m): L1 cos(alpha) + L2 sin(beta) at best
  double retract_radius = 0.0;  // the smallest disk about the base holding P2, P3, P4 (m)
};

// lift_limit in closed form; retract_radius by a grid search over the joint bounds, which finds
// it from above (to about 0.04 m on the default arm).
ArmEnvelope arm_envelope(const config::ArmConfig& arm);

}  // namespace rmpc::control
