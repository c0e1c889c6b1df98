// RmpcController: Algorithm 1 of the paper, for the whole arm. The arm follows the phase-based
// nominal trajectory while nothing threatens it. Each sample every measured object is predicted
// over the horizon, p_hat(t + i dt) = p + v (age + i dt) (compensating the measurement's delay),
// its radius grown by the arm's capsule radius, a margin and r_v t + a_max t^2 / 2 with
// t = age + i dt, the reach the velocity error and the object's own acceleration bound allow (W';
// a_max = 0 is the paper's constant velocity). p, v, age and r_v are the object's track
// (ObjectTracker); with RmpcSettings::track_objects off, its latest measurement and r_v = delta_v
// (the paper's). Where a predicted object touches the footprint of
// the nominal plan's links (their projection on the floor) within the horizon, a collision is
// imminent: the controller switches to the RMPC whole-arm-rmpc (nlp/whole_arm_rmpc.h), with X
// tightened into X_r(k) stage by stage for every object in the arm's vertical plane at that stage:
//  - flying over, when the arm can lift link L3 above the object's measured height plus delta_z
//    and a height margin: the floor of P3 and P4 rises to it, and P2 and P3 stay inside the
//    object's inner edge (its grown distance from the base), so L1 and L2 pass beside it;
//  - retracting, when it cannot, or when pulling inside the object's inner edge asks less of the
//    arm than lifting over it (it then passes in front of the object): the whole arm stays
//    inside that edge;
// and until the arm can have retracted or lifted for an object, its base rotation stays out of
// the object's sector, or, with the arm in it from the first stage, turns out of it as fast as the
// base can. The reach also shrinks by delta_r. It solves warm-started and applies the
// first input. The paper's cost has no progress term; the reference problem's theta tracking keeps
// the task moving: theta_ref is the nominal plan's base rotation one horizon ahead, and the
// phase clock runs through the transit phases, and through descending and lifting as far as the
// arm has got. When the nominal plan has been clear for a while, and the path converging to it
// (the rejoin's law rolled out over the horizon) keeps clear of every prediction, the arm rejoins
// it at its nearest point ahead, converging to it rather than jumping.
//
// The sector rule holds behind the base too: until the arm is ready for an object, the stretch of
// its plane behind the base that the links can lean back into by a stage keeps out of the
// object's sector as well (ObjectSector).
//
// No stage's disks ask for less than the arm can reach by then from where it is (RadialBox: an
// object's edge inside that finds the arm not ready), nor its bearing bounds for a bearing the
// base cannot reach (BearingBounds), so no problem is posed infeasible on their account.
//
// A solve that fails or runs over its budget falls back to the previous plan's next input, else
// to a stop, and is counted with its cause. The budget is in Ipopt iterations by default, so a
// simulated run depends only on its inputs (the same on any machine, under any load); real-time
// use sets the wall-clock budget instead (SolveBudget::kWallClock). An object whose inner edge
// comes within the smallest radius the arm can retract into within the horizon (one walking into
// the base) is beyond what the constraints can keep clear of: every sample's command is checked
// against its reach over the sample (the arm's sweep under the command, the measurement's age,
// the track's bound), and one that could touch it is replaced by a protective stop, which lasts
// until a command passes (docs/decisions.md, "The protective stop"). With a guard
// (RmpcSettings::guard) every measurement passes a MeasurementGuard first: the controller plans on
// what it accepts and predicts, and stops (with the guard's cause) when the guard finds the
// prediction unsound.
//
// A pick or a place an object keeps the arm from (StationWatch: the phase clock held there, the
// object the one whose prediction comes deepest into the nominal plan's footprint) is reported in
// Command::blocked. While it is, the RMPC itself takes the arm to its waiting pose: R_in and R_out
// shrink towards home's radii as fast as the arm retracts, leaving the ring about it free for
// anyone passing, and with the object on the station (its disc covering it) theta_ref is home's
// bearing, out of the station's way (otherwise the arm stays at the bearing the RMPC steers to,
// ready to go on). Every object's constraints stay in force, so the wait is as safe as any RMPC
// step. Once the plan at the station is clear of the predictions, the arm rejoins the plan as
// after any RMPC episode (the nearest point between where the RMPC took over and the station) and
// the watch lifts the blockage as the phase clock moves.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/controller.h"
#include "rmpc/control/guard_settings.h"
#include "rmpc/control/linear_solver.h"
#include "rmpc/control/measurement_guard.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/object_tracker.h"
#include "rmpc/control/predicted_disc.h"
#include "rmpc/control/radial_box.h"
#include "rmpc/control/solve_budget.h"
#include "rmpc/control/station_watch.h"
#include "rmpc/solver/nlp_solver.h"

namespace rmpc::control {

struct RmpcSettings {
  double link_radius = 0.1;    // the arm's capsule radius (m)
  double margin = 0.25;        // added to every object's radius for the footprint test (m)
  double height_margin = 0.2;  // the raised floor clears h + delta_z by this (m)
  double lift_reserve = 0.15;  // fly over only objects this far below lift_limit() (m)
  double retract_speed = 0.8;  // the disks shrink no faster than this from the arm (m/s)
  // Each object predicted from its track (ObjectTracker: the velocity's error bound narrowed by
  // its history); false: from its latest measurement alone, with delta_v (the paper's).
  bool track_objects = true;
  SolveBudget budget = SolveBudget::kIterations;
  double solve_budget_ms = kDefaultSolveBudgetMs;  // kWallClock: a slower solve is not used (< dt)
  // kIterations: a solve taking more Ipopt iterations (warm start and cold retry together) is
  // not used.
  int solve_budget_iterations = kDefaultSolveBudgetIterations;
  int clear_samples = 3;           // samples without threat before rejoining
  double tracking_gain = 2.0;      // K on the nominal (1/s)
  double rejoin_window = 4.0;      // phase time searched ahead for the rejoin point (s)
  double rejoin_speed = 1.0;       // the phase clock's speed while converging to the plan
  int warm_start_age = 3;          // samples a solution stays a warm start
  double rejoin_tolerance = 0.03;  // back on the trajectory (rad, max over the joints)
  // The protective stop's anticipation (s): an object whose reach comes within the radius the arm
  // retracts into this soon stops the arm at once. 0: the stop begins only when the sample's
  // command could bring the arm into such an object's reach, which is what keeps it safe.
  double stop_horizon = 0.0;
  double done_tolerance = 0.01;                         // at the final state (rad)
  LinearSolver linear_solver = LinearSolver::kRmpcLdl;  // Ipopt's
  // Every measurement checked, and unmeasured objects predicted (MeasurementGuard); none: the
  // measurements are taken as they come.
  std::optional<GuardSettings> guard;
  // While the nominal plan or a rejoin is followed and an object's prediction comes within
  // watch_distance (m) of the plan's footprint over the horizon and one stage beyond it (where the
  // next sample's test reaches), the RMPC solves the next sample's problem in the background, its
  // result never the command, so that a takeover starts warm from it rather than cold
  // (docs/decisions.md, "Background solves before a takeover").
  bool background_solves = true;
  double watch_distance = 0.0;
  // Injected solver faults (0: none): every k-th solve fails without running, or is taken as
  // over its budget after running (FallbackCause::kInjected, kInjectedSlow).
  int inject_failure_every = 0;
  int inject_slow_every = 0;

  // Empty when every field holds a value the controller can use, else what is wrong, naming
  // the first field that is not (the guard's settings are MeasurementGuard's to check).
  std::string problem() const;
};

class RmpcController final : public Controller {
 public:
  // package: the whole-arm-rmpc solver package for this arm (linked, or built at run time with
  // rmpc::builder). Throws std::invalid_argument with settings.problem() when the settings are
  // not valid, and naming the package and the block if it lacks a block the controller reads or
  // sets (w: u, x; p: x0, theta_ref, z_req, R_in, R_out, theta_lo, theta_hi) or one has another
  // shape.
  RmpcController(const config::ArmConfig& arm, NominalTrajectory trajectory,
                 solver::SolverPackage package, const RmpcSettings& settings = {});

  std::string_view name() const override { return "rmpc"; }
  Command step(const Measurement& m) override;
  int cycles_done() const override;
  bool task_done() const override { return done_; }

  double phase_time() const { return s_; }
  double d_min() const { return d_min_; }  // Algorithm 1's d_min at the last sample (m)
  // The highest P3 can reach (m), and the smallest radius about the base the whole arm can
  // retract into (m), from the joint bounds.
  double lift_limit() const { return lift_limit_; }
  double retract_radius() const { return retract_radius_; }
  int fallbacks() const { return fallbacks_; }
  const NominalTrajectory& trajectory() const { return trajectory_; }
  const std::optional<Blockage>& blocked() const { return watch_.blocked(); }

 private:
  struct Threat {
    bool any = false;   // an object touches the nominal plan's footprint within the horizon
    bool stop = false;  // an object at the base within stop_horizon: stop at once
    // An object comes within watch_distance of the footprint within the horizon or one stage on.
    bool watch = false;
  };
  // Fills the stage constraints z_req_, r_in_, r_out_, theta_lo_, theta_hi_ from the
  // predictions, and at_base_; the arm's vertical plane at stage i is taken from the last RMPC
  // plan while there is one, else from the nominal trajectory.
  Threat assess(const Measurement& m);
  // The radii the arm can reach from x by the end of stage k (0-based), computed for all the
  // stages at the first ask of an assess().
  const RadialBox& reachable(const model::Joints<double>& x, std::size_t k);
  // Does the arm's motion from x at rates u over the next sample keep clear of the reach of every
  // object at the base (at_base_)?
  bool sweep_clear(const model::Joints<double>& x, const model::Joints<double>& u) const;
  // The sample's command by the threat, before the protective stop's check.
  Command command(const Measurement& m, const Threat& threat);
  // The input that follows the nominal trajectory at phase time s, its clock running at
  // `factor`, converging from x with the tracking gain.
  model::Joints<double> nominal_input(const model::Joints<double>& x, double s,
                                      double factor) const;
  Command nominal_command(const model::Joints<double>& x, double factor);
  // The rejoin's input from x to the plan, its phase clock at s running at rejoin_speed.
  model::Joints<double> rejoin_input(const model::Joints<double>& x, double s) const;
  Command rmpc_command(const Measurement& m);
  // Entry (k, i) of a block of the solver's parameter vector.
  double& param(const solver::LayoutBlock& b, int k, int i = 0);
  // The RMPC's parameters for this sample (params_): x0, theta_ref and the stage constraints.
  void set_parameters(const Measurement& m);
  // Did a solve that succeeded run over the budget?
  bool over_budget(const solver::SolveSummary& s) const;
  // A background solve of this sample's problem (Command::background): it keeps the warm start
  // recent, and changes nothing else the controller decides with.
  void solve_in_background(const Measurement& m, Command& cmd);
  // One sample, before the station watch.
  Command sample(const Measurement& m);
  // One sample on the measurement the guard (if any) let through.
  Command decide(const Measurement& m);
  // Enters State::kStopped for `cause`: the protective stop's command.
  Command stop(StopCause cause);
  // The solver's first-time setup, at construction rather than in the first takeover's solve.
  void prepare_solver();
  // The solve of this sample's problem (posed `lead` samples ahead: 1 for a background solve),
  // or none (an injected failure: a default, failed summary).
  solver::SolveSummary solve(bool inject_failure, int lead);
  // How this sample's problem is started: cold; from the last solution's primal shifted, after
  // a far turn of the progress reference; or warm from the last solution shifted, primal and
  // dual, with the options for a problem that moved since (its constraints, where the arm is)
  // or for one that did not.
  enum class Start { kCold, kTurned, kMoved, kNear };
  // `shift`: the stages from the last solution's problem to this one.
  Start start_for(int shift) const;
  // The end of the phase times a rejoin may aim at: a window ahead of the phase clock, ending
  // before a pick or a place.
  double window_end() const;
  // The point of the plan nearest x, from the takeover to the window's end.
  double rejoin_point(const model::Joints<double>& x) const;
  // Where a rejoin from x aims: the latest point before the window's transit ends that it is
  // back on the plan from within the horizon and by that end, if later than rejoin_point(x).
  double rejoin_target(const model::Joints<double>& x) const;
  // Does the rejoin from m.x to the plan at phase time s keep clear of the predictions?
  bool rejoin_clear(const Measurement& m, double s) const;
  double grown(const ObjectMeasurement& o, double ahead) const;  // the object's reach (m)
  // How far an object can be from its prediction `ahead` seconds on (m): W' without the radii,
  // with the tracker's bound on its velocity and the object's own acceleration bound.
  double reach(const ObjectMeasurement& o, double ahead) const;
  model::Joints<double> clamp(model::Joints<double> u, const model::Joints<double>& x) const;

  // The package's blocks the controller reads (w) and sets (p), looked up by name once.
  struct Layout {
    solver::LayoutBlock u, x, x0, theta_ref, z_req, r_in, r_out, theta_lo, theta_hi;
  };
  static Layout layout_of(const solver::SolverPackage& package);

  config::ArmConfig arm_;
  NominalTrajectory trajectory_;
  solver::NlpSolver solver_;
  RmpcSettings settings_;
  int horizon_;
  Layout layout_;
  double s_ = 0.0, s_switch_ = 0.0, d_min_ = 0.0;
  enum class State { kNominal, kRmpc, kRejoin, kStopped } state_ = State::kNominal;
  StopCause stop_cause_ = StopCause::kNone;  // why it entered State::kStopped
  int clear_count_ = 0, fallbacks_ = 0;
  bool done_ = false, have_plan_ = false;
  double lift_limit_ = 0.0, retract_radius_ = 0.0;
  double wait_in_ = 0.0, wait_out_ = 0.0;  // the waiting pose's R_in and R_out (m)
  std::vector<double> z_req_, r_in_, r_out_, theta_lo_, theta_hi_, params_;
  std::vector<PredictedDisc> predictions_;  // assess()'s, stages 1..N of every object
  std::vector<RadialBox> boxes_;            // reachable()'s, per stage
  bool boxes_ready_ = false;                // set by this sample's assess()
  // assess()'s: the objects whose inner edge comes within retract_radius_ inside the horizon,
  // which no retraction keeps clear of (pointing into the sample's measurement).
  std::vector<const ObjectMeasurement*> at_base_;
  std::vector<model::Joints<double>> plan_x_;  // the last plan's states x_1 .. x_N
  std::vector<model::Joints<double>> plan_u_;  // and inputs u_0 .. u_{N-1}
  std::vector<model::Vec3<double>> plan_ee_;   // and the end effector along x_1 .. x_N
  int plan_age_ = 0;                           // samples since the plan was made
  int since_solve_ = -1;                       // samples since the last good solve (-1: none)
  // previous_ was posed one sample ahead of the sample that solved it (a background solve).
  int ahead_ = 0;
  long solves_ = 0;  // solves asked for, for the injected faults
  solver::Solution previous_;
  std::vector<double> previous_params_;                // the parameters previous_ solved
  solver::Solution warm_start_;                        // previous_ shifted, for the next warm solve
  int moved_set_ = 0, near_set_ = 0, turned_set_ = 0;  // solver_'s warm-start option sets
  std::optional<MeasurementGuard> guard_;
  ObjectTracker tracker_;  // between the guard (if any) and decide()
  ClockHolder holder_;     // assess()'s: the object nearest to hitting the plan, if any
  StationWatch watch_;
};

}  // namespace rmpc::control
