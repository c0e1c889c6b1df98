// Command: a controller's decision for one sample: the joint rates to apply and why.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {

enum class Mode {
  kNominal,  // following the phase-based trajectory
  kRmpc,     // the RMPC safety mode
  kRejoin,   // returning to the nominal trajectory after the RMPC
  kSlowed,   // the baseline's active region: reduced speed
  kStopped,  // the baseline's critical region, or a protective stop
};

// Why a solve's result was not used (Command::fallback).
enum class FallbackCause {
  kNone,
  kSolveFailed,     // Ipopt failed (infeasible, restoration failed, its own max_iter, ...)
  kOverTime,        // over the wall-clock budget (real time)
  kOverIterations,  // over the iteration budget (simulation)
};

const char* mode_name(Mode m);
const char* fallback_cause_name(FallbackCause c);  // "solve failed", "over time", ...
// The mode mode_name() names, nullopt for any other name.
std::optional<Mode> mode_from_name(std::string_view name);

struct Command {
  model::Joints<double> u = model::Joints<double>::Zero();  // joint rates (rad/s)
  Mode mode = Mode::kNominal;
  bool fallback = false;  // the solver failed or ran over its budget; a safe action was taken
  FallbackCause cause = FallbackCause::kNone;  // why, when fallback
  bool solved = false;                         // an optimisation ran this sample
  double solve_ms = 0.0;
  int iterations = 0;
  // The planned end-effector path over the horizon while the RMPC is active (for the report).
  std::vector<model::Vec3<double>> plan;
};

}  // namespace rmpc::control
