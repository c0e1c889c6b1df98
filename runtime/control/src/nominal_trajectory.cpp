#include "rmpc/control/nominal_trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "rmpc/config/plausible_range.h"
#include "rmpc/control/arm_inverse_kinematics.h"
#include "rmpc/model/feasible_set.h"

namespace rmpc::control {
namespace {

constexpr double kEps = 1e-9;
constexpr double kPeakRate = 15.0 / 8.0;  // max of q'(tau) for the quintic q

double quintic(double tau) {
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

// The rate bound on the side joint i moves towards (>= 0).
double rate_limit(const std::array<model::Interval, 4>& rates, int i, double direction) {
  const auto& r = rates[static_cast<std::size_t>(i)];
  return direction >= 0.0 ? r.upper : -r.lower;
}

// In double: a long dwell or a slow rate bound may need more steps than an int holds, which the
// constructor refuses before converting.
double whole_steps(double t, double dt) {
  return std::ceil(t / dt - kEps);
}

}  // namespace

NominalTrajectory::NominalTrajectory(const config::ArmConfig& arm, const PickAndPlaceTask& task,
                                     double rate_margin)
    : dt_(arm.dt), cycles_(task.cycles), task_(task) {
  if (task.cycles < 1)
    throw std::invalid_argument(
        fmt::format("pick-and-place task: cycles must be at least 1, not {}", task.cycles));
  if (!(task.dwell >= 0.0))
    throw std::invalid_argument(
        fmt::format("pick-and-place task: dwell must be >= 0, not {}", task.dwell));
  if (!(rate_margin > 0.0 && rate_margin <= 1.0))
    throw std::invalid_argument(
        fmt::format("nominal trajectory: rate margin {} is not in (0, 1]", rate_margin));
  if (!(dt_ > 0.0))
    throw std::invalid_argument(fmt::format("nominal trajectory: dt {} is not > 0", dt_));
  const model::FeasibleSet xs = arm.feasible_set();
  for (const auto& r : xs.rates)
    if (!r.contains(0.0))
      throw std::invalid_argument(fmt::format(
          "nominal trajectory: rate bound [{}, {}] excludes 0: the arm cannot stand still", r.lower,
          r.upper));

  // Waypoints, each theta taken nearest the previous one.
  const ArmInverseKinematics ik(arm);
  const auto solve = [&ik](const char* what, const Eigen::Vector3d& p, double theta_ref) {
    try {
      return ik.solve(p, theta_ref);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("pick-and-place task: {}: {}", what, e.what()));
    }
  };
  const Eigen::Vector3d up(0.0, 0.0, task.approach_height);
  auto& w = waypoints_;
  w.home =
      solve("home", task.home, 0.5 * (arm.joint_bounds.theta.lower + arm.joint_bounds.theta.upper));
  w.above_pick = solve("above the pick", task.pick + up, w.home[3]);
  w.pick = solve("pick", task.pick, w.above_pick[3]);
  w.above_place = solve("above the place", task.place + up, w.above_pick[3]);
  w.place = solve("place", task.place, w.above_place[3]);

  // One cycle's segments, in samples.
  struct Step {
    Phase phase;
    const Joints* from;
    const Joints* to;
    bool dwell;
  };
  const Step cycle[] = {
      {Phase::kApproach, &w.home, &w.above_pick, false},
      {Phase::kDescend, &w.above_pick, &w.pick, false},
      {Phase::kPick, &w.pick, &w.pick, true},
      {Phase::kLift, &w.pick, &w.above_pick, false},
      {Phase::kTransfer, &w.above_pick, &w.above_place, false},
      {Phase::kDescend, &w.above_place, &w.place, false},
      {Phase::kPlace, &w.place, &w.place, true},
      {Phase::kLift, &w.place, &w.above_place, false},
      {Phase::kReturn, &w.above_place, &w.home, false},
  };
  const auto steps_of = [&](const Step& st) {
    if (st.dwell) return whole_steps(task.dwell, dt_);
    const Joints delta = *st.to - *st.from;
    double t = 0.0;
    for (int i = 0; i < 4; ++i) {
      if (std::abs(delta[i]) < kEps) continue;
      const double limit = rate_limit(xs.rates, i, delta[i]);
      if (!(limit > 0.0))
        throw std::invalid_argument(fmt::format(
            "nominal trajectory: joint {} must move in {} but its rate bound on that side is 0", i,
            phase_name(st.phase)));
      t = std::max(t, kPeakRate * std::abs(delta[i]) / (rate_margin * limit));
    }
    return whole_steps(t, dt_);
  };

  // The length is checked before anything is stored: a task longer than the longest run could
  // never be done.
  std::array<double, std::size(cycle)> steps{};
  double per_cycle = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) per_cycle += steps[i] = steps_of(cycle[i]);
  const double total = per_cycle * cycles_;
  if (!(total <= static_cast<double>(config::limits::kMaxSamplesPerRun)))
    throw std::invalid_argument(fmt::format(
        "pick-and-place task: its nominal trajectory takes {:.0f} samples ({} cycles of {:.0f}), "
        "more than the limit of {} samples of a run: fewer cycles, shorter dwells or faster "
        "rate bounds",
        total, cycles_, per_cycle, config::limits::kMaxSamplesPerRun));

  int k = 0;
  x_.reserve(static_cast<std::size_t>(total) + 1);
  x_.push_back(w.home);
  for (int c = 0; c < cycles_; ++c) {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Step& st = cycle[i];
      Segment seg;
      seg.phase = st.phase;
      seg.cycle = c;
      seg.first_step = k;
      seg.steps = static_cast<int>(steps[i]);
      seg.start = k * dt_;
      seg.end = (k + seg.steps) * dt_;
      seg.from = *st.from;
      seg.to = *st.to;
      for (int j = 1; j <= seg.steps; ++j) {
        const double q = quintic(static_cast<double>(j) / seg.steps);
        x_.push_back(j == seg.steps ? seg.to : Joints(seg.from + q * (seg.to - seg.from)));
      }
      k += seg.steps;
      segments_.push_back(seg);
    }
    if (c == 0) steps_per_cycle_ = k;
  }

  u_.assign(x_.size(), Joints::Zero());
  for (std::size_t i = 0; i + 1 < x_.size(); ++i) {
    u_[i] = (x_[i + 1] - x_[i]) / dt_;
    for (int j = 0; j < 4; ++j)
      if (u_[i][j] != 0.0)
        max_rate_ratio_ =
            std::max(max_rate_ratio_, std::abs(u_[i][j]) / rate_limit(xs.rates, j, u_[i][j]));
  }

  // The rest of X at every sample: the reach disc and the floor and ceiling at P4.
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
