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

const char* mode_name(Mode m);
// The mode mode_name() names, nullopt for any other name.
std::optional<Mode> mode_from_name(std::string_view name);

struct Command {
  model::Joints<double> u = model::Joints<double>::Zero();  // joint rates (rad/s)
  Mode mode = Mode::kNominal;
  bool fallback = false;  // the solver failed or ran over its budget; a safe action was taken
  bool solved = false;    // an optimisation ran this sample
  double solve_ms = 0.0;
  int iterations = 0;
  // The planned end-effector path over the horizon while the RMPC is active (for the report).
  std::vector<model::Vec3<double>> plan;
};

}  // namespace rmpc::control
