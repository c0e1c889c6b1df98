// Command: a controller's decision for one sample: the joint rates to apply and why.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "rmpc/control/blockage.h"
#include "rmpc/control/guard_event.h"
#include "rmpc/control/predicted_disc.h"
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
  kInjected,        // a solver failure the scenario injected ([faults.solver] fail_every)
  kInjectedSlow,    // a solve the scenario made run over its budget ([faults.solver] slow_every)
};

// Why the arm stands still (Command::stop_cause, with Mode::kStopped).
enum class StopCause {
  kNone,
  kObjectAtBase,    // the RMPC: an object comes soon within the radius the arm retracts into
  kCriticalRegion,  // the baseline: an object within r3
  kObjectLost,      // an object unmeasured (or measured invalidly) beyond the guard's limit
  kNeverValid,      // an object reported with no valid measurement of it yet
};

const char* mode_name(Mode m);
const char* fallback_cause_name(FallbackCause c);  // "solve failed", "over time", ...
const char* stop_cause_name(StopCause c);          // "object at base", "object lost", ...
// The mode mode_name() names, nullopt for any other name.
std::optional<Mode> mode_from_name(std::string_view name);

struct Command {
  model::Joints<double> u = model::Joints<double>::Zero();  // joint rates (rad/s)
  Mode mode = Mode::kNominal;
  bool fallback = false;  // the solver failed or ran over its budget; a safe action was taken
  FallbackCause cause = FallbackCause::kNone;  // why, when fallback
  StopCause stop_cause = StopCause::kNone;     // why, when the arm is made to stand still
  bool solved = false;                         // an optimisation ran this sample
  double solve_ms = 0.0;
  double solve_cpu_ms = 0.0;  // the solve's thread CPU time: its cost without the machine's load
  int iterations = 0;
  // A background solve this sample (RmpcController: the RMPC's problem solved while the nominal
  // plan is followed, to warm-start a takeover); it never decides u, and solved, solve_ms and
  // iterations above are not its.
  struct BackgroundSolve {
    bool solved = false;
    double ms = 0.0, cpu_ms = 0.0;
    int iterations = 0;
  } background;
  // The planned end-effector path over the horizon when the RMPC solved this sample (for the
  // report); valid until the controller's next step.
  std::span<const model::Vec3<double>> plan;
  // What the controller's measurement guard found this sample (empty without a guard); valid
  // until the controller's next step.
  std::span<const GuardEvent> guard_events;
  // Where the controller assumed each object it planned on to be, stage by stage (empty when it
  // predicted none); valid until the controller's next step.
  std::span<const PredictedDisc> predictions;
  // The station an object keeps the arm from (StationWatch), while it does.
  std::optional<Blockage> blocked;
};

}  // namespace rmpc::control
