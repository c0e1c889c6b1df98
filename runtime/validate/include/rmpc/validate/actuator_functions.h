// ActuatorFunctions: one actuator model's generated C (rmpc-actuator-codegen, from
// rmpc/model/actuator_model.h): its right-hand side with the exact Jacobians, and its Euler and
// RK4 discretisations over one sample with their Jacobians, as dense Eigen results. Holds its
// work array, so a call allocates nothing once the outputs are sized; not thread-safe.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rmpc/model/actuator_model.h"
#include "rmpc/model/discretisation.h"
#include "rmpc/solver/solver_package.h"

namespace rmpc::validate {

using State = Eigen::VectorXd;
using Joints = model::Joints<double>;

class ActuatorFunctions {
 public:
  // Throws std::invalid_argument naming a parameter the model uses that is not positive (tau;
  // omega, zeta, accel_max) or not finite.
  ActuatorFunctions(model::ActuatorModel model, const model::ActuatorParameters<double>& params);

  int states() const { return n_; }
  // The state at rest at joints q (rates and accelerations zero).
  State at_rest(const Joints& q) const;

  // f = x', and when not null the dense f_x (n x n) and f_u (n x 4).
  void rhs(const double* x, const Joints& u, double* f, Eigen::MatrixXd* f_x = nullptr,
           Eigen::MatrixXd* f_u = nullptr) const;
  // One sample of the discretisation; jac (when not null) = d x_next / d (x, u), n x (n + 4).
  State step(model::Integrator integrator, const State& x, const Joints& u, double dt,
             Eigen::MatrixXd* jac = nullptr) const;

 private:
  using Generated = solver::PackageSymbols::Function;  // the C entry points of one function
  model::ActuatorParameters<double> params_;
  int n_ = 0;
  const Generated* rhs_ = nullptr;
  const Generated* euler_ = nullptr;
  const Generated* rk4_ = nullptr;
  mutable std::vector<double> work_, sparse_;
};

}  // namespace rmpc::validate
