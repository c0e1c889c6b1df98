#include "rmpc/control/nominal_trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "rmpc/config/plausible_range.h"
#include "rmpc/control/arm_inverse_kinematics.h"
#include "rmpc/model/feasible_set.h"

namespace rmpc::control {
namespace {

using Joints = NominalTrajectory::Joints;
using Waypoints = NominalTrajectory::Waypoints;

constexpr double kEps = 1e-9;

// The rate bound on the side joint i moves towards (>= 0).
double rate_limit(const std::array<model::Interval, 4>& rates, int i, double direction) {
  const auto& r = rates[static_cast<std::size_t>(i)];
  return direction >= 0.0 ? r.upper : -r.lower;
}

// In double: a long dwell may need more steps than an int holds, which the constructor refuses
// before converting.
double whole_steps(double t, double dt) {
  return std::ceil(t / dt - kEps);
}

void check_inputs(const config::ArmConfig& arm, const PickAndPlaceTask& task, double rate_margin) {
  if (task.cycles < 1)
    throw std::invalid_argument(
        fmt::format("pick-and-place task: cycles must be at least 1, not {}", task.cycles));
  if (!(task.dwell >= 0.0))
    throw std::invalid_argument(
        fmt::format("pick-and-place task: dwell must be >= 0, not {}", task.dwell));
  if (!(rate_margin > 0.0 && rate_margin <= 1.0))
    throw std::invalid_argument(
        fmt::format("nominal trajectory: rate margin {} is not in (0, 1]", rate_margin));
  if (!(arm.dt > 0.0))
    throw std::invalid_argument(fmt::format("nominal trajectory: dt {} is not > 0", arm.dt));
  for (const auto& r : arm.rate_bounds.as_array())
    if (!r.contains(0.0))
      throw std::invalid_argument(fmt::format(
          "nominal trajectory: rate bound [{}, {}] excludes 0: the arm cannot stand still", r.lower,
          r.upper));
  for (std::size_t i = 0; i < 4; ++i)
    if (!(arm.acceleration_bounds[i] > 0.0) || !std::isfinite(arm.acceleration_bounds[i]))
      throw std::invalid_argument(
          fmt::format("nominal trajectory: the acceleration bound of joint {} is {}, not a "
                      "positive number",
                      i, arm.acceleration_bounds[i]));
}

// Each theta taken nearest the previous one.
Waypoints make_waypoints(const config::ArmConfig& arm, const PickAndPlaceTask& task) {
  const ArmInverseKinematics ik(arm);
  const auto solve = [&ik](const char* what, const Eigen::Vector3d& p, double theta_ref) {
    try {
      return ik.solve(p, theta_ref);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("pick-and-place task: {}: {}", what, e.what()));
    }
  };
  const Eigen::Vector3d up(0.0, 0.0, task.approach_height);
  Waypoints w;
  w.home =
      solve("home", task.home, 0.5 * (arm.joint_bounds.theta.lower + arm.joint_bounds.theta.upper));
  w.above_pick = solve("above the pick", task.pick + up, w.home[3]);
  w.pick = solve("pick", task.pick, w.above_pick[3]);
  w.above_place = solve("above the place", task.place + up, w.above_pick[3]);
  w.place = solve("place", task.place, w.above_place[3]);
  return w;
}

struct Step {
  Phase phase;
  const Joints* from;
  const Joints* to;
  bool dwell;
};

std::array<Step, 9> cycle_steps(const Waypoints& w) {
  return {{
      {Phase::kApproach, &w.home, &w.above_pick, false},
      {Phase::kDescend, &w.above_pick, &w.pick, false},
      {Phase::kPick, &w.pick, &w.pick, true},
      {Phase::kLift, &w.pick, &w.above_pick, false},
      {Phase::kTransfer, &w.above_pick, &w.above_place, false},
      {Phase::kDescend, &w.above_place, &w.place, false},
      {Phase::kPlace, &w.place, &w.place, true},
      {Phase::kLift, &w.place, &w.above_place, false},
      {Phase::kReturn, &w.above_place, &w.home, false},
  }};
}

// The path's bounds on ds/dt and d2s/dt2 for q = from + s delta: the tightest joint's.
struct PathBounds {
  double rate = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
};

PathBounds path_bounds(const config::ArmConfig& arm, const Step& st, double rate_margin) {
  const auto rates = arm.rate_bounds.as_array();
  const Joints delta = *st.to - *st.from;
  PathBounds b;
  for (int i = 0; i < 4; ++i) {
    const double d = std::abs(delta[i]);
    if (d < kEps) continue;
    const double limit = rate_limit(rates, i, delta[i]);
    if (!(limit > 0.0))
      throw std::invalid_argument(fmt::format(
          "nominal trajectory: joint {} must move in {} but its rate bound on that side is 0", i,
          phase_name(st.phase)));
    b.rate = std::min(b.rate, rate_margin * limit / d);
    b.acceleration =
        std::min(b.acceleration, arm.acceleration_bounds[static_cast<std::size_t>(i)] / d);
  }
  return b;
}

// The unscaled rate of interval k of an n-interval profile (in s per second).
double profile_rate(const PathBounds& b, double dt, double n, double k) {
  const double ramp = b.acceleration * dt * std::min(k + 0.5, n - k - 0.5);
  return std::min(b.rate, ramp);
}

// Distance covered by the n-interval profile.
double profile_distance(const PathBounds& b, double dt, double n) {
  double sum = 0.0;
  for (double k = 0.0; k < n; k += 1.0) sum += profile_rate(b, dt, n, k);
  return sum * dt;
}

// The fewest intervals whose profile covers s from 0 to 1 (a double: it may exceed an int, which
// the caller refuses); 0 for a move that does not move. Above `most`, `most` + 1.
double move_steps(const PathBounds& b, double dt, double most) {
  if (!std::isfinite(b.rate)) return 0.0;
  // Start a sample below the continuous trapezoid's time: the sampled profile, taken at the
  // intervals' midpoints, gains a little at the corners, and usually needs a sample or two more.
  const double cruise = b.rate * b.rate / b.acceleration;
  const double t =
      cruise >= 1.0 ? 2.0 / std::sqrt(b.acceleration) : 1.0 / b.rate + b.rate / b.acceleration;
  double n = std::max(1.0, std::floor(t / dt) - 1.0);
  while (n <= most && profile_distance(b, dt, n) < 1.0 - kEps) n += 1.0;
  return std::min(n, most + 1.0);
}

// s at the end of each of the n intervals: the profile's partial sums scaled to end at 1.
std::vector<double> move_profile(const PathBounds& b, double dt, int n) {
  std::vector<double> s(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (int k = 0; k < n; ++k) s[static_cast<std::size_t>(k)] = sum += profile_rate(b, dt, n, k);
  for (double& v : s) v /= sum;
  return s;
}

using Steps = std::array<Step, 9>;
using Lengths = std::array<double, 9>;
using Profiles = std::array<std::vector<double>, 9>;

// The samples and segments of every cycle: each cycle repeats the first's.
void sample_cycles(const Steps& steps, const Lengths& lengths, const Profiles& profiles, int cycles,
                   double dt, std::vector<NominalTrajectory::Segment>& segments,
                   std::vector<Joints>& x) {
  int k = 0;
  x.push_back(*steps[0].from);
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Step& st = steps[i];
      NominalTrajectory::Segment seg;
      seg.phase = st.phase;
      seg.cycle = c;
      seg.first_step = k;
      seg.steps = static_cast<int>(lengths[i]);
      seg.start = k * dt;
      seg.end = (k + seg.steps) * dt;
      seg.from = *st.from;
      seg.to = *st.to;
      for (int j = 0; j < seg.steps; ++j) {
        const bool last = j + 1 == seg.steps;
        x.push_back(st.dwell || last ? seg.to
                                     : Joints(seg.from + profiles[i][static_cast<std::size_t>(j)] *
                                                             (seg.to - seg.from)));
      }
      k += seg.steps;
      segments.push_back(seg);
    }
  }
}

struct Measures {
  std::vector<Joints> u;  // one per sample, the last 0
  double rate_ratio = 0.0, acceleration_ratio = 0.0, jerk = 0.0;
};

// The rates of the samples and their largest rate, rate change and jerk.
Measures measure(const config::ArmConfig& arm, const std::vector<Joints>& x) {
  const auto rates = arm.rate_bounds.as_array();
  const double dt = arm.dt;
  Measures m;
  m.u.assign(x.size(), Joints::Zero());
  for (std::size_t k = 0; k + 1 < x.size(); ++k) m.u[k] = (x[k + 1] - x[k]) / dt;
  Joints before = Joints::Zero(), change_before = Joints::Zero();  // at rest before the start
  for (const Joints& u : m.u) {
    const Joints change = u - before;
    for (int j = 0; j < 4; ++j) {
      if (u[j] != 0.0)
        m.rate_ratio = std::max(m.rate_ratio, std::abs(u[j]) / rate_limit(rates, j, u[j]));
      m.acceleration_ratio = std::max(
          m.acceleration_ratio,
          std::abs(change[j]) / (dt * arm.acceleration_bounds[static_cast<std::size_t>(j)]));
      m.jerk = std::max(m.jerk, std::abs(change[j] - change_before[j]) / (dt * dt));
    }
    before = u;
    change_before = change;
  }
  return m;
}

}  // namespace

NominalTrajectory::NominalTrajectory(const config::ArmConfig& arm, const PickAndPlaceTask& task,
                                     double rate_margin)
    : dt_(arm.dt), cycles_(task.cycles), task_(task) {
  check_inputs(arm, task, rate_margin);
  waypoints_ = make_waypoints(arm, task);
  const Steps steps = cycle_steps(waypoints_);

  // The length is checked before anything is stored: a task longer than the longest run could
  // never be done.
  const auto most = static_cast<double>(config::limits::kMaxSamplesPerRun);
  Lengths lengths{};
  double per_cycle = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i)
    per_cycle += lengths[i] = steps[i].dwell
                                  ? whole_steps(task.dwell, dt_)
                                  : move_steps(path_bounds(arm, steps[i], rate_margin), dt_, most);
  const double total = per_cycle * cycles_;
  if (!(total <= most))
    throw std::invalid_argument(fmt::format(
        "pick-and-place task: its nominal trajectory takes {:.0f} samples ({} cycles of {:.0f}), "
        "more than the limit of {} samples of a run: fewer cycles, shorter dwells or faster "
        "rate or acceleration bounds",
        total, cycles_, per_cycle, config::limits::kMaxSamplesPerRun));

  Profiles profiles;
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (!steps[i].dwell)
      profiles[i] =
          move_profile(path_bounds(arm, steps[i], rate_margin), dt_, static_cast<int>(lengths[i]));
  x_.reserve(static_cast<std::size_t>(total) + 1);
  sample_cycles(steps, lengths, profiles, cycles_, dt_, segments_, x_);
  steps_per_cycle_ = static_cast<int>(per_cycle);
  Measures m = measure(arm, x_);
  u_ = std::move(m.u);
  max_rate_ratio_ = m.rate_ratio;
  max_acceleration_ratio_ = m.acceleration_ratio;
  max_jerk_ = m.jerk;
  check_feasible(arm);
}

// The rest of X at every sample: the reach disc and the floor and ceiling at P4.
void NominalTrajectory::check_feasible(const config::ArmConfig& arm) const {
  const model::FeasibleSet xs = arm.feasible_set();
  for (int i = 0; i <= last_step(); ++i) {
    const Eigen::Vector3d p4 = model::end_effector(arm.links, sample(i));
    const double s = i * dt_;
    const char* problem = nullptr;
    if (model::reach_residual(p4, xs.reach_radius) > kEps)
      problem = "the end effector is beyond the reach radius";
    else if (model::floor_residual(p4, xs.floor) > kEps)
      problem = "the end effector is below the floor";
    else if (model::ceiling_residual(p4, xs.ceiling) > kEps)
      problem = "the end effector is above the ceiling";
    if (problem)
      throw std::invalid_argument(fmt::format(
          "nominal trajectory leaves X at s = {:.2f} s ({}): {}, P4 = ({:.3f}, {:.3f}, {:.3f})", s,
          phase_name(phase(s)), problem, p4.x(), p4.y(), p4.z()));
  }
}

int NominalTrajectory::step_of(double s) const {
  const int k = static_cast<int>(std::floor(s / dt_ + kEps));
  return std::clamp(k, 0, last_step());
}

NominalTrajectory::Joints NominalTrajectory::x(double s) const {
  const int k = step_of(s);
  if (k >= last_step()) return x_.back();
  const double frac = std::clamp(s / dt_ - k, 0.0, 1.0);
  return sample(k) + frac * (sample(k + 1) - sample(k));
}

NominalTrajectory::Joints NominalTrajectory::u(double s) const {
  return u_[static_cast<std::size_t>(step_of(s))];
}

const NominalTrajectory::Segment& NominalTrajectory::segment(double s) const {
  const int k = step_of(s);
  // The last segment starting at or before k (zero-length segments are passed over).
  auto it = std::upper_bound(segments_.begin(), segments_.end(), k,
                             [](int step, const Segment& seg) { return step < seg.first_step; });
  return it == segments_.begin() ? segments_.front() : *(it - 1);
}

int NominalTrajectory::cycle(double s) const {
  return std::min(cycles_completed(s), cycles_ - 1);
}

int NominalTrajectory::cycles_completed(double s) const {
  if (steps_per_cycle_ == 0) return cycles_;
  return std::min(step_of(s) / steps_per_cycle_, cycles_);
}

double NominalTrajectory::nearest_ahead(const Joints& x, double s_from, double window) const {
  const double s0 = std::clamp(s_from, 0.0, duration());
  const double s1 = std::clamp(s_from + std::max(window, 0.0), s0, duration());
  double best_s = s0;
  double best = (this->x(s0) - x).squaredNorm();
  const int k1 = step_of(s1);
  for (int k = step_of(s0) + 1; k <= k1; ++k) {
    const double d = (sample(k) - x).squaredNorm();
    if (d < best) {
      best = d;
      best_s = k * dt_;
    }
  }
  return best_s;
}

}  // namespace rmpc::control
