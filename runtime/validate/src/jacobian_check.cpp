#include "rmpc/validate/jacobian_check.h"

#include <algorithm>
#include <stdexcept>

namespace rmpc::validate {

JacobianCheck jacobian_check(const ActuatorFunctions& functions, CvodeIntegrator& cvode,
                             const std::vector<State>& states, const std::vector<Joints>& inputs,
                             double dt) {
  if (states.empty() || states.size() != inputs.size())
    throw std::invalid_argument("jacobian_check: needs as many inputs as states, at least one");
  JacobianCheck c;
  Eigen::MatrixXd s, j;
  for (std::size_t i = 0; i < states.size(); ++i) {
    cvode.sample(states[i], inputs[i], dt, s);
    const double scale = s.norm();
    for (model::Integrator m : {model::Integrator::kEuler, model::Integrator::kRk4}) {
      functions.step(m, states[i], inputs[i], dt, &j);
      double& e = m == model::Integrator::kEuler ? c.euler : c.rk4;
      e = std::max(e, (s - j).norm() / scale);
    }
  }
  c.points = static_cast<int>(states.size());
  return c;
}

}  // namespace rmpc::validate
