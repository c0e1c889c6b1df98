// What a validation ran with, in one line: the actuator model and its parameters, and CVODE's
// method and tolerances.
#pragma once

#include <fmt/format.h>

#include <string>

#include "rmpc/validate/cvode_integrator.h"

namespace rmpc::validate {

inline std::string describe(model::ActuatorModel m, const model::ActuatorParameters<double>& p) {
  switch (m) {
    case model::ActuatorModel::kZeroOrderHold:
      return "zoh (rates held)";
    case model::ActuatorModel::kFirstOrderLag:
      return fmt::format("lag (tau {} s)", p.tau);
    case model::ActuatorModel::kSecondOrder:
      return fmt::format("second-order (omega {} rad/s, zeta {}, accel_max {} rad/s^2)", p.omega,
                         p.zeta, p.accel_max);
  }
  return "";
}

inline std::string describe(model::ActuatorModel m, const model::ActuatorParameters<double>& p,
                            const CvodeOptions& c) {
  return fmt::format("actuator {}, CVODE {} rtol {:g} atol {:g}", describe(m, p),
                     c.method == CvodeOptions::Method::kBdf ? "BDF" : "Adams", c.rtol, c.atol);
}

}  // namespace rmpc::validate
