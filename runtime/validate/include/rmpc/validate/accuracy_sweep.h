// accuracy_sweep: how far the discrete models are from the continuous truth as the sample time
// and the actuator model vary. For each sample time the nominal motion of a task (the phase-based
// plan of control::NominalTrajectory, sampled at that dt; no objects) gives the commands, held
// over each sample; they drive, from rest:
//   - the RMPC's plan, the kinematic Euler model x += dt u (the nominal samples themselves);
//   - the Euler and the RK4 discretisation of the actuator model (generated C);
//   - the actuator model integrated by CVODE, the truth.
// Each row gives the largest end-effector error of the three against the truth over the samples,
// the observed order of Euler and RK4 between this dt and the previous one,
// log(e_prev / e) / log(dt_prev / dt), the deepest violation of X_r by the truth between samples
// and at them, and the CVODES check of the discrete Jacobians.
#pragma once

#include <cstdio>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/pick_and_place_task.h"
#include "rmpc/validate/jacobian_check.h"

namespace rmpc::validate {

struct SweepOptions {
  std::vector<double> sample_times{0.2, 0.1, 0.05, 0.02};  // (s), in decreasing order
  std::vector<model::ActuatorModel> models{std::begin(model::kActuatorModels),
                                           std::end(model::kActuatorModels)};
  model::ActuatorParameters<double> parameters;
  CvodeOptions cvode{CvodeOptions::Method::kBdf, 1e-12, 1e-14, 100000};
  int dense_points = 10;     // per sample, for the inter-sample violation
  int jacobian_points = 10;  // samples at which the Jacobian check is made
};

// An error at or below this is the truth's own accuracy: no order is computed from it.
inline constexpr double kExactBelow = 1e-9;

struct SweepRow {
  model::ActuatorModel model = model::ActuatorModel::kZeroOrderHold;
  double dt = 0.0;
  int samples = 0;
  double plan_error = 0.0;   // max |P4| error of the kinematic Euler plan (m)
  double euler_error = 0.0;  // of the Euler discretisation of the actuator model (m)
  double rk4_error = 0.0;    // of its RK4 discretisation (m)
  double euler_order = 0.0;  // NaN for the first dt or an exact error
  double rk4_order = 0.0;
  double violation = 0.0;          // deepest residual of X_r on the truth between samples
  int violation_constraint = -1;   // XrConstraints index, -1 when none
  double sampled_violation = 0.0;  // deepest on the plan at the samples
  JacobianCheck jacobian;
};

// Throws std::invalid_argument for an empty or non-decreasing list of sample times, and what
// control::NominalTrajectory throws for a task the arm cannot do at some dt.
std::vector<SweepRow> accuracy_sweep(const config::ArmConfig& arm,
                                     const control::PickAndPlaceTask& task,
                                     const SweepOptions& options = {});

void print_sweep(std::FILE* out, const std::vector<SweepRow>& rows, const SweepOptions& options);

}  // namespace rmpc::validate
