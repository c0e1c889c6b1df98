// run_validation: a closed-loop run replayed through the continuous truth. The run's logged
// commands, held over each sample, drive the selected actuator model from rest at the run's first
// state, integrated by CVODE; the run's own states are the Euler prediction the controller
// planned with (the simulator advances exactly by x += dt u). Reported: the joint and end-effector
// errors at the samples, the whole-arm clearance to the scenario's objects at the samples and
// continuously (at dense points of CVODE's interpolant), the inter-sample violation of each
// constraint of X_r, and the CVODES check of the discrete Jacobians along the run.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/validate/cvode_integrator.h"
#include "rmpc/validate/jacobian_check.h"
#include "rmpc/validate/xr_constraints.h"

namespace rmpc::validate {

struct ValidationOptions {
  model::ActuatorModel actuator = model::ActuatorModel::kZeroOrderHold;
  model::ActuatorParameters<double> parameters;
  CvodeOptions cvode;
  int dense_points = 20;     // per sample, for the continuous clearance and constraints
  int jacobian_points = 20;  // samples, evenly spread, at which the Jacobian check is made
};

// One point of the continuous trajectory.
struct DenseSample {
  double t = 0.0;
  State x;
  Eigen::Vector3d p4 = Eigen::Vector3d::Zero();
  double clearance = 0.0;  // to the nearest present object (m), +inf when none
};

struct ValidationReport {
  model::ActuatorModel actuator = model::ActuatorModel::kZeroOrderHold;
  model::ActuatorParameters<double> parameters;
  CvodeOptions cvode;
  double dt = 0.0;
  int samples = 0;
  int dense_points = 0;
  long cvode_steps = 0;
  std::array<double, 4> joint_error{};  // the largest |q_cvode - q_euler| per joint (rad)
  double p4_error = 0.0;                // the largest |P4_cvode - P4_euler| (m)
  double p4_error_t = 0.0;              // where (s)
  double sampled_clearance = 0.0;       // the smallest at the samples (m)
  double substep_clearance = 0.0;       // the simulator's, at its sub-steps (m)
  double continuous_clearance = 0.0;    // the smallest at the dense points (m)
  double continuous_clearance_t = 0.0;  // where (s)
  std::vector<ConstraintViolation> constraints;
  JacobianCheck jacobian;
  std::vector<DenseSample> dense;
};

// Throws std::invalid_argument when the run does not match the scenario (sim::check_run_matches)
// or a sample's state or command is not finite, std::runtime_error when CVODE fails; the
// messages name the run's file (run.file) where it has one, and the sample's time.
ValidationReport validate_run(const sim::Scenario& scenario, const sim::RunResult& run,
                              const ValidationOptions& options = {});

void print_validation(std::FILE* out, const ValidationReport& report);

// t, the state (q0..q3, then r0..r3 and a0..a3 as the model has them), p4x, p4y, p4z, clearance.
// Throws std::runtime_error naming the file when it cannot be written.
void write_dense_csv(const std::filesystem::path& path, const ValidationReport& report);

}  // namespace rmpc::validate
