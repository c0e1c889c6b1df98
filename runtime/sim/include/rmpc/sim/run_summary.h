// RunSummary: the figures of one closed-loop run, for the report and for comparing controllers,
// with the two smoothness measures of the end effector they are built from.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>

namespace rmpc::sim {

// Below the floor by more than the solver's constraint tolerance and the Euler model's error.
inline constexpr double kFloorTolerance = 1e-3;  // (m)

struct RunSummary {
  bool task_done = false;
  double completion_time = 0.0;  // (s) when the controller reported the task done; NaN if never
  int cycles_done = 0;
  double simulated_time = 0.0;  // (s)
  int samples = 0;

  // Whole-arm safety, over every sub-step check of the run.
  double min_clearance = 0.0;  // (m), +inf when no object was ever present
  // Contact episodes (clearance <= 0), once per object per episode, in three classes: those no
  // controller could have avoided (CollisionEvent::unavoidable), and of the others those the
  // arm's motion made and those where an object walked into the arm standing still
  // (CollisionEvent::arm_stopped).
  int collisions = 0;
  int struck_while_stopped = 0;
  int unavoidable_contacts = 0;
  // The controller's predicted discs (Command::predictions) checked against the truth at their
  // stage's sample, and those the object's axis was outside of (while it was present).
  long predictions_checked = 0;
  long prediction_misses = 0;

  double time_stopped = 0.0;  // (s) in Mode::kStopped
  int stops = 0;              // episodes in Mode::kStopped (protective stops, the baseline's r3)
  // and by cause (control::StopCause), counted as a stop begins and as its cause changes (one
  // kept stopped by a near object and then by a lost one counts for both):
  int stops_at_base = 0, stops_critical = 0, stops_object_lost = 0, stops_never_valid = 0;

  // Fault events (RunResult::events): faults injected, measurements the guard refused, and
  // object-samples it predicted instead.
  int faults_injected = 0;
  int measurements_rejected = 0;
  int predictions = 0;
  // Commands the safety monitor slowed or replaced by a stop (0 without one).
  int monitor_interventions = 0;
  double time_rmpc = 0.0;  // (s) in Mode::kRmpc or Mode::kRejoin
  // Stations an object kept the arm from (RunEventKind::kBlocked, until kUnblocked or the end).
  int blocks = 0;
  double time_blocked = 0.0;  // (s)
  // Why the task is not done, empty when it is: "blocked at the place by object 3 since 12.4 s",
  // "protective stop (object lost) since 80.0 s" or "time ran out" (fill_outcome).
  std::string unfinished;
  enum class Outcome { kDone, kBlocked, kStopped, kTimeRanOut };
  Outcome outcome() const;  // the kind of unfinished (kTimeRanOut for any other text)

  // Solver effort over the samples that solved (all 0 when none did): Ipopt iterations (the
  // same on any machine) and wall times (not).
  int solves = 0;
  long iterations_total = 0;
  int iterations_median = 0;
  int iterations_p99 = 0;  // nearest rank
  int iterations_max = 0;
  double solve_ms_median = 0.0;
  double solve_ms_p99 = 0.0;  // nearest rank
  double solve_ms_max = 0.0;
  int fallbacks = 0;  // and by cause (control::FallbackCause):
  int fallbacks_failed = 0, fallbacks_over_time = 0, fallbacks_over_iterations = 0;
  int fallbacks_injected = 0;  // kInjected and kInjectedSlow

  int joint_bound_violations = 0;  // sampled states with a joint outside its bounds
  // The workspace floor z_min (a table, the ground) under P3 and P4, the links' lowest points:
  // their least height above it over the sampled states, and the states more than
  // kFloorTolerance below it.
  double min_floor_height = 0.0;  // (m)
  int floor_violations = 0;
  int rate_bound_violations = 0;  // commands with a rate outside its bounds (applied unclamped)

  double rms_jerk = 0.0;       // RMS of |P4'''| (m/s^3), third finite differences of P4
  int vertical_reversals = 0;  // sign changes of dz4/dt, ignoring |dz4/dt| < 0.02 m/s

  double wall_time = 0.0;         // (s) of the loop
  double real_time_factor = 0.0;  // simulated time / wall time
};

// RMS over k of |p[k+3] - 3 p[k+2] + 3 p[k+1] - p[k]| / dt^3; 0 for fewer than four points.
double rms_jerk(std::span<const Eigen::Vector3d> p, double dt);

// Sign changes of (z[k+1] - z[k]) / dt along p, skipping the differences whose magnitude is
// below `threshold` (m/s), so a hold or noise does not count as a reversal.
int vertical_reversals(std::span<const Eigen::Vector3d> p, double dt, double threshold = 0.02);

}  // namespace rmpc::sim
