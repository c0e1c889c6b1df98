#include "rmpc/validate/actuator_functions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "actuator_models.h"

namespace rmpc::validate {

namespace {

#define RMPC_ACT_FUNCTION(name) RMPC_SOLVER_PACKAGE_FUNCTION(rmpc_act_, name)

// Scatters output j of f (compressed columns, as the generated C writes it) into a dense matrix.
void scatter(const int* sp, const double* nz, Eigen::MatrixXd& dense) {
  const int rows = sp[0], cols = sp[1];
  const int* colind = sp + 2;
  const int* row = sp + 3 + cols;
  dense.setZero(rows, cols);
  for (int c = 0; c < cols; ++c)
    for (int k = colind[c]; k < colind[c + 1]; ++k) dense(row[k], c) = nz[k];
}

int nnz(const int* sp) {
  return sp[2 + sp[1]];
}

}  // namespace

ActuatorFunctions::ActuatorFunctions(model::ActuatorModel model,
                                     const model::ActuatorParameters<double>& params)
    : params_(params), n_(model::actuator_states(model)) {
  auto positive = [](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(
          fmt::format("actuator parameter {} = {} must be positive", name, v));
  };
  if (model == model::ActuatorModel::kFirstOrderLag) positive("tau", params.tau);
  if (model == model::ActuatorModel::kSecondOrder) {
    positive("omega", params.omega);
    positive("zeta", params.zeta);
    positive("accel_max", params.accel_max);
  }
  static const Generated table[3][3] = {
      {RMPC_ACT_FUNCTION(zoh_rhs), RMPC_ACT_FUNCTION(zoh_euler), RMPC_ACT_FUNCTION(zoh_rk4)},
      {RMPC_ACT_FUNCTION(lag_rhs), RMPC_ACT_FUNCTION(lag_euler), RMPC_ACT_FUNCTION(lag_rk4)},
      {RMPC_ACT_FUNCTION(so_rhs), RMPC_ACT_FUNCTION(so_euler), RMPC_ACT_FUNCTION(so_rk4)}};
  const auto& row = table[static_cast<int>(model)];
  rhs_ = &row[0];
  euler_ = &row[1];
  rk4_ = &row[2];
  int work = 0, out = 0;
  for (const Generated* g : {rhs_, euler_, rk4_}) {
    work = std::max(work, g->work_size());
    for (int j = 0; j < (g == rhs_ ? 3 : 2); ++j) out = std::max(out, nnz(g->sparsity_out(j)));
  }
  work_.resize(static_cast<std::size_t>(work));
  sparse_.resize(3 * static_cast<std::size_t>(out));
}

State ActuatorFunctions::at_rest(const Joints& q) const {
  State x = State::Zero(n_);
  x.head<4>() = q;
  return x;
}

void ActuatorFunctions::rhs(const double* x, const Joints& u, double* f, Eigen::MatrixXd* f_x,
                            Eigen::MatrixXd* f_u) const {
  const double p[4] = {params_.tau, params_.omega, params_.zeta, params_.accel_max};
  const std::size_t stride = sparse_.size() / 3;
  const double* arg[3] = {x, u.data(), p};
  double* res[3] = {f, f_x ? sparse_.data() : nullptr, f_u ? sparse_.data() + stride : nullptr};
  rhs_->eval(arg, res, work_.data());
  if (f_x) scatter(rhs_->sparsity_out(1), res[1], *f_x);
  if (f_u) scatter(rhs_->sparsity_out(2), res[2], *f_u);
}

State ActuatorFunctions::step(model::Integrator integrator, const State& x, const Joints& u,
                              double dt, Eigen::MatrixXd* jac) const {
  const Generated* g = integrator == model::Integrator::kEuler ? euler_ : rk4_;
  const double p[4] = {params_.tau, params_.omega, params_.zeta, params_.accel_max};
  State next(n_);
  const double* arg[4] = {x.data(), u.data(), p, &dt};
  double* res[2] = {next.data(), jac ? sparse_.data() : nullptr};
  g->eval(arg, res, work_.data());
  if (jac) scatter(g->sparsity_out(1), res[1], *jac);
  return next;
}

}  // namespace rmpc::validate
