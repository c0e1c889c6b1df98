#include "rmpc/validate/accuracy_sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/validate/xr_constraints.h"
#include "validation_text.h"

namespace rmpc::validate {
namespace {

double order(double e_prev, double e, double dt_prev, double dt) {
  if (!(e_prev > kExactBelow && e > kExactBelow)) return std::numeric_limits<double>::quiet_NaN();
  return std::log(e_prev / e) / std::log(dt_prev / dt);
}

SweepRow sweep_one(const config::ArmConfig& arm, const control::NominalTrajectory& plan,
                   model::ActuatorModel m, const SweepOptions& o) {
  const double dt = arm.dt;
  const ActuatorFunctions f(m, o.parameters);
  CvodeIntegrator cvode(f, o.cvode);
  ViolationTracker truth_violations(XrConstraints::of(arm));
  SweepRow row;
  row.model = m;
  row.dt = dt;
  row.samples = plan.sample_count();
  const int intervals = plan.sample_count() - 1;
  const int stride = std::max(1, intervals / std::max(1, o.jacobian_points));
  std::vector<State> jac_x;
  std::vector<Joints> jac_u;
  State truth = f.at_rest(plan.sample(0)), euler = truth, rk4 = truth;
  auto p4 = [&](const State& x) { return model::end_effector(arm.links, model::joints_of(x)); };
  for (int k = 0;; ++k) {
    const Eigen::Vector3d p_true = p4(truth);
    const Joints& planned = plan.sample(k);
    const Eigen::Vector3d p_plan = model::end_effector(arm.links, planned);
    row.plan_error = std::max(row.plan_error, (p_plan - p_true).norm());
    row.euler_error = std::max(row.euler_error, (p4(euler) - p_true).norm());
    row.rk4_error = std::max(row.rk4_error, (p4(rk4) - p_true).norm());
    truth_violations.sample(k * dt, planned, p_plan);
    if (k == intervals) break;
    const Joints u = (plan.sample(k + 1) - planned) / dt;
    if (k % stride == 0) {
      jac_x.push_back(truth);
      jac_u.push_back(u);
    }
    truth = cvode.sample(truth, u, dt, o.dense_points, [&](double h, const State& x) {
      truth_violations.dense(k * dt + h, model::joints_of(x), p4(x));
    });
    euler = f.step(model::Integrator::kEuler, euler, u, dt);
    rk4 = f.step(model::Integrator::kRk4, rk4, u, dt);
  }
  const auto v = truth_violations.result();
  row.violation = truth_violations.worst_depth(&row.violation_constraint);
  for (const ConstraintViolation& c : v)
    row.sampled_violation = std::max(row.sampled_violation, c.sampled_depth);
  row.jacobian = jacobian_check(f, cvode, jac_x, jac_u, dt);
  return row;
}

}  // namespace

std::vector<SweepRow> accuracy_sweep(const config::ArmConfig& arm,
                                     const control::PickAndPlaceTask& task, const SweepOptions& o) {
  if (o.sample_times.empty()) throw std::invalid_argument("accuracy_sweep: no sample times");
  for (std::size_t i = 0; i < o.sample_times.size(); ++i)
    if (!(o.sample_times[i] > 0.0) || (i > 0 && !(o.sample_times[i] < o.sample_times[i - 1])))
      throw std::invalid_argument(
          fmt::format("accuracy_sweep: sample times must be positive and decreasing, got {}",
                      fmt::join(o.sample_times, ", ")));
  std::vector<SweepRow> rows;
  for (model::ActuatorModel m : o.models) {
    const std::size_t first = rows.size();
    for (double dt : o.sample_times) {
      config::ArmConfig at_dt = arm;
      at_dt.dt = dt;
      rows.push_back(sweep_one(at_dt, control::NominalTrajectory(at_dt, task), m, o));
      SweepRow& r = rows.back();
      r.euler_order = r.rk4_order = std::numeric_limits<double>::quiet_NaN();
      if (rows.size() > first + 1) {
        const SweepRow& p = rows[rows.size() - 2];
        r.euler_order = order(p.euler_error, r.euler_error, p.dt, r.dt);
        r.rk4_order = order(p.rk4_error, r.rk4_error, p.dt, r.dt);
      }
    }
  }
  return rows;
}

void print_sweep(std::FILE* out, const std::vector<SweepRow>& rows, const SweepOptions& o) {
  fmt::print(
      out, "Accuracy sweep: the nominal task's commands, held; CVODE {} rtol {:g} atol {:g}\n",
      o.cvode.method == CvodeOptions::Method::kBdf ? "BDF" : "Adams", o.cvode.rtol, o.cvode.atol);
  for (model::ActuatorModel m : o.models) fmt::print(out, "  {}\n", describe(m, o.parameters));
  fmt::print(out,
             "Errors: max |P4 - P4_cvode| over the samples (m). Order: between this dt and the "
             "one above. Violation: deepest residual of X_r (rad or m) on the CVODE trajectory "
             "between samples; the plan at the samples in brackets. Jacobian: max relative "
             "error of the discrete model's against CVODES.\n\n");
  fmt::print(out,
             "| actuator | dt (s) | plan (x += dt u) | Euler | order | RK4 | order | "
             "inter-sample violation | Jacobian Euler | Jacobian RK4 |\n");
  fmt::print(out, "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|\n");
  auto ord = [](double p) { return std::isnan(p) ? std::string("-") : fmt::format("{:.2f}", p); };
  for (const SweepRow& r : rows) {
    const std::string violation =
        r.violation_constraint < 0
            ? fmt::format("none [{:.1e}]", r.sampled_violation)
            : fmt::format("{:.2e} {} [{:.1e}]", r.violation,
                          XrConstraints::name(r.violation_constraint), r.sampled_violation);
    fmt::print(out, "| {} | {} | {:.2e} | {:.2e} | {} | {:.2e} | {} | {} | {:.1e} | {:.1e} |\n",
               model::actuator_name(r.model), r.dt, r.plan_error, r.euler_error, ord(r.euler_order),
               r.rk4_error, ord(r.rk4_order), violation, r.jacobian.euler, r.jacobian.rk4);
  }
}

}  // namespace rmpc::validate
