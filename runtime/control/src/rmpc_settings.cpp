// RmpcSettings::problem(): every field checked, the first one wrong named.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "rmpc/control/rmpc_controller.h"

namespace rmpc::control {
namespace {

// "" when value is finite and above (or at, with zero_ok) zero, else what is wrong with field.
std::string check_number(const char* field, double value, bool zero_ok) {
  if (std::isfinite(value) && (value > 0.0 || (zero_ok && value == 0.0))) return {};
  return fmt::format("RmpcSettings::{} = {} must be {}", field, value,
                     zero_ok ? "finite and not negative" : "finite and positive");
}

std::string check_count(const char* field, int value, int least) {
  if (value >= least) return {};
  return fmt::format("RmpcSettings::{} = {} must be at least {}", field, value, least);
}

}  // namespace

std::string RmpcSettings::problem() const {
  const std::string numbers[] = {
      check_number("link_radius", link_radius, true),
      check_number("margin", margin, true),
      check_number("height_margin", height_margin, true),
      check_number("lift_reserve", lift_reserve, true),
      check_number("retract_speed", retract_speed, false),
      check_number("solve_budget_ms", solve_budget_ms, false),
      check_count("solve_budget_iterations", solve_budget_iterations, 1),
      check_count("clear_samples", clear_samples, 1),
      check_number("tracking_gain", tracking_gain, false),
      check_number("rejoin_window", rejoin_window, false),
      check_number("rejoin_speed", rejoin_speed, false),
      check_count("warm_start_age", warm_start_age, 0),
      check_number("watch_distance", watch_distance, true),
      check_number("rejoin_tolerance", rejoin_tolerance, false),
      check_number("stop_horizon", stop_horizon, true),
      check_number("done_tolerance", done_tolerance, false),
      check_count("inject_failure_every", inject_failure_every, 0),
      check_count("inject_slow_every", inject_slow_every, 0),
  };
  for (const std::string& p : numbers)
    if (!p.empty()) return p;
  if (budget != SolveBudget::kIterations && budget != SolveBudget::kWallClock)
    return fmt::format("RmpcSettings::budget = {} is not a SolveBudget", static_cast<int>(budget));
  if (linear_solver != LinearSolver::kRmpcLdl && linear_solver != LinearSolver::kMumps)
    return fmt::format("RmpcSettings::linear_solver = {} is not a LinearSolver",
                       static_cast<int>(linear_solver));
  return {};  // guard: MeasurementGuard checks its GuardSettings
}

}  // namespace rmpc::control
