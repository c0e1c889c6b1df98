// NominalTrajectory: the phase-based nominal motion of a pick-and-place task (Sec. III-C), built
// once per task and then only read.
//
// The task's points become joint-space waypoints by ArmInverseKinematics with the gripper
// vertical (gamma = 0): home, above the pick (pick + approach_height in z), the pick, above the
// place and the place. Each cycle moves through them in the phases of phase.h; every move follows
// the straight joint-space line between two waypoints, q = from + s (to - from), all joints
// together (they start and end at once, the slowest joint sets the time), with a time-optimal
// trapezoidal profile of s for the arm's rate bounds (times rate_margin, 1 by default) and its
// acceleration bounds, both on every joint. The profile is built in samples of the arm's dt: the
// rate of sample interval k is proportional to min(V, A dt (k + 1/2), A dt (N - k - 1/2)), V and
// A being the path's rate and acceleration bounds from the tightest joint, with the fewest
// samples N that cover the move, scaled down to end exactly at the waypoint. So every move starts
// and ends at rest, the rate changes by at most a_i dt per sample on joint i (across moves too:
// half a step at each end) and the rates stay within the bounds. The dwells last `dwell` rounded
// up to whole samples, at rest. The samples x_k at s = k dt come with the rates
// u_k = (x_{k+1} - x_k) / dt, so the Euler model of eqs. (4)-(10) driven by u_k reproduces them
// exactly. Each move is a convex combination of two waypoints within the joint bounds, so the
// samples are within the joint bounds; the constructor checks the rest of X (reach and height of
// P4) at every sample.
//
// Phase time s runs from 0 to duration() (clamped): x(s) interpolates the samples linearly and
// u(s) is the rate of the sample interval holding s (0 from the end on).
#pragma once

#include <cstddef>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/pick_and_place_task.h"
#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {

class NominalTrajectory {
 public:
  using Joints = model::Joints<double>;

  struct Waypoints {
    Joints home, above_pick, pick, above_place, place;
  };

  // One move or dwell: samples first_step .. first_step + steps, i.e. s in [start, end].
  struct Segment {
    Phase phase = Phase::kApproach;
    int cycle = 0;       // 0-based
    int first_step = 0;  // index of its first sample
    int steps = 0;       // its length in samples
    double start = 0.0;  // first_step * dt (s)
    double end = 0.0;    // (first_step + steps) * dt (s)
    Joints from = Joints::Zero();
    Joints to = Joints::Zero();
  };

  // Throws std::invalid_argument when a point of the task is out of reach or beyond the joint
  // bounds (naming the point), when the task's numbers are invalid (cycles < 1, dwell < 0), when
  // a rate bound excludes 0, an acceleration bound is not positive, rate_margin is not in (0, 1],
  // or a sample leaves X (naming s and the phase).
  NominalTrajectory(const config::ArmConfig& arm, const PickAndPlaceTask& task,
                    double rate_margin = 1.0);

  double dt() const { return dt_; }
  double duration() const { return dt_ * last_step(); }
  double cycle_duration() const { return dt_ * steps_per_cycle_; }
  int cycles() const { return cycles_; }
  const PickAndPlaceTask& task() const { return task_; }
  const Waypoints& waypoints() const { return waypoints_; }
  const std::vector<Segment>& segments() const { return segments_; }

  // The samples x_k, k = 0 .. sample_count() - 1, at s = k dt.
  int sample_count() const { return static_cast<int>(x_.size()); }
  const Joints& sample(int k) const { return x_[static_cast<std::size_t>(k)]; }
  const Joints& start_state() const { return x_.front(); }
  const Joints& final_state() const { return x_.back(); }

  // The state and the rates at phase time s (clamped to [0, duration()]).
  Joints x(double s) const;
  Joints u(double s) const;
  const Segment& segment(double s) const;
  Phase phase(double s) const { return segment(s).phase; }
  // The cycle s is in (0-based, cycles() - 1 at the end) and the cycles completed by s.
  int cycle(double s) const;
  int cycles_completed(double s) const;

  // The phase time in [s_from, s_from + window] (clamped to the trajectory) whose state is
  // closest to x in the Euclidean norm of the joints: s_from or one of the sample times after
  // it, the earliest on a tie. For rejoining the trajectory after a detour.
  double nearest_ahead(const Joints& x, double s_from, double window) const;

  // max over the samples and joints of |u_i| / (the rate bound on u_i's side): <= rate_margin.
  double max_rate_ratio() const { return max_rate_ratio_; }
  // max over the samples and joints of |u_{k+1,i} - u_{k,i}| / (dt a_i), the rate change against
  // the acceleration bound (u_{-1} = 0): <= 1.
  double max_acceleration_ratio() const { return max_acceleration_ratio_; }
  // max over the samples and joints of the jerk |u_{k+2} - 2 u_{k+1} + u_k| / dt^2 (rad/s^3), of
  // the sampled motion (a trapezoid's acceleration steps at once, so about max a_i / dt).
  double max_jerk() const { return max_jerk_; }

 private:
  int last_step() const { return static_cast<int>(x_.size()) - 1; }
  int step_of(double s) const;  // the sample interval holding s, in [0, last_step()]
  // Throws when a sample leaves the rest of X (reach, floor, ceiling), naming s and the phase.
  void check_feasible(const config::ArmConfig& arm) const;

  double dt_;
  int cycles_;
  int steps_per_cycle_ = 0;
  PickAndPlaceTask task_;
  Waypoints waypoints_;
  std::vector<Segment> segments_;
  std::vector<Joints> x_;  // samples
  std::vector<Joints> u_;  // rates, one per sample (the last is 0)
  double max_rate_ratio_ = 0.0;
  double max_acceleration_ratio_ = 0.0;
  double max_jerk_ = 0.0;
};

}  // namespace rmpc::control
