// jacobian_check: the generated Jacobian of a discrete model (Euler or RK4 of an actuator model,
// d x_{k+1} / d (x_k, u_k)) against the Jacobian of the continuous flow over the same sample,
// computed by CVODES forward sensitivities. The relative error ||S - J||_F / ||S||_F is what the
// discretisation costs in the Jacobian the optimiser sees: at CVODE's tolerance where the
// discretisation is exact (the zero-order hold), otherwise the local error of one sample,
// O(dt^2) for Euler and O(dt^5) for RK4.
#pragma once

#include <vector>

#include "rmpc/validate/cvode_integrator.h"

namespace rmpc::validate {

struct JacobianCheck {
  double euler = 0.0;  // the largest relative error over the points
  double rk4 = 0.0;
  int points = 0;
};

// At each (states[i], inputs[i]) over one sample of dt. Throws std::invalid_argument when the
// lists differ in length or are empty.
JacobianCheck jacobian_check(const ActuatorFunctions& functions, CvodeIntegrator& cvode,
                             const std::vector<State>& states, const std::vector<Joints>& inputs,
                             double dt);

}  // namespace rmpc::validate
