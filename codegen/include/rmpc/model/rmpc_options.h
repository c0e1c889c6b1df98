// RmpcOptions: the numbers an RMPC formulation (rmpc/nlp/paper_rmpc.h, whole_arm_rmpc.h) is
// made from: the arm's geometry and sets, the sample time, the horizon and the weights of
// eq. (27). The generator's own input, so that it needs no configuration reader: the runtime
// fills it from an arm file (ArmConfig::rmpc_options).
#pragma once

#include <array>

#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/discretisation.h"
#include "rmpc/model/feasible_set.h"

namespace rmpc::model {

struct RmpcOptions {
  LinkLengths links;
  FeasibleSet feasible;  // joint and rate bounds, reach radius, floor, ceiling
  double dt = 0.1;       // sample time (s)
  int horizon = 20;      // N
  std::array<double, 4> weights{1.0, 3.0, 5.0, 100.0};  // c1..c4
  double slack_max = 3.0;                               // 0 <= eps_k <= slack_max
  double progress_weight = 10.0;                        // w_theta
  // The dynamics constraints x_{k+1} = F(x_k, u_k): Euler (the paper's, and the reference
  // problem's) or RK4 of x' = u. Under the hold both are exact; RK4 only rounds differently.
  Integrator integrator = Integrator::kEuler;
};

}  // namespace rmpc::model
