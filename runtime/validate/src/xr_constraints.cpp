#include "rmpc/validate/xr_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rmpc/model/feasible_set.h"

namespace rmpc::validate {

XrConstraints XrConstraints::of(const config::ArmConfig& arm) {
  return {arm.joint_bounds.as_array(),
          model::tighten(arm.feasible_set(), arm.disturbance_set().in_arm_space(arm.dt))};
}

const char* XrConstraints::name(int i) {
  static const char* names[kCount] = {"alpha >= lower", "alpha <= upper", "beta >= lower",
                                      "beta <= upper",  "gamma >= lower", "gamma <= upper",
                                      "theta >= lower", "theta <= upper", "reach",
                                      "floor",          "ceiling"};
  return names[i];
}

std::array<double, XrConstraints::kCount> XrConstraints::residuals(
    const model::Joints<double>& q, const Eigen::Vector3d& p4) const {
  std::array<double, kCount> r{};
  for (int j = 0; j < 4; ++j) {
    r[2 * static_cast<std::size_t>(j)] = joints[static_cast<std::size_t>(j)].lower - q[j];
    r[2 * static_cast<std::size_t>(j) + 1] = q[j] - joints[static_cast<std::size_t>(j)].upper;
  }
  r[8] = std::hypot(p4[0], p4[1]) - set.reach_radius;  // in metres, not squared as in the NLP
  r[9] = model::floor_residual(p4, set.floor);
  r[10] = model::ceiling_residual(p4, set.ceiling);
  // Rounding is not a violation (as in the simulator's bound checks): a joint held on its bound,
  // as gamma = 0 is, integrates to within a few ulps of it on either side.
  for (double& v : r)
    if (v > 0.0 && v <= kTolerance) v = 0.0;
  return r;
}

ViolationTracker::ViolationTracker(const XrConstraints& constraints) : c_(constraints) {
  for (int i = 0; i < XrConstraints::kCount; ++i)
    v_[static_cast<std::size_t>(i)].name = XrConstraints::name(i);
}

void ViolationTracker::close_interval(const std::array<double, XrConstraints::kCount>& end) {
  // The interval that just ended: violated inside, while both ends (the samples) satisfied it.
  for (std::size_t i = 0; i < v_.size(); ++i)
    if (interval_max_[i] > 0.0 && sample_start_[i] <= 0.0 && end[i] <= 0.0)
      ++v_[i].missed_intervals;
}

void ViolationTracker::sample(double t, const model::Joints<double>& q, const Eigen::Vector3d& p4) {
  const auto r = c_.residuals(q, p4);
  if (started_) close_interval(r);
  for (std::size_t i = 0; i < v_.size(); ++i) {
    v_[i].sampled_depth = std::max(v_[i].sampled_depth, r[i]);
    sample_start_[i] = r[i];
    interval_max_[i] = -std::numeric_limits<double>::infinity();
  }
  if (!started_) {
    for (std::size_t i = 0; i < v_.size(); ++i) {
      last_[i] = r[i];
      v_[i].continuous_depth = std::max(v_[i].continuous_depth, r[i]);
      if (r[i] > 0.0) v_[i].episodes = 1;
    }
    last_t_ = t;
    started_ = true;
  }
}

void ViolationTracker::dense(double t, const model::Joints<double>& q, const Eigen::Vector3d& p4) {
  const auto r = c_.residuals(q, p4);
  const double h = t - last_t_;
  for (std::size_t i = 0; i < v_.size(); ++i) {
    ConstraintViolation& v = v_[i];
    const double a = last_[i], b = r[i];
    if (a > 0.0 && b > 0.0)
      v.duration += h;
    else if (a > 0.0 || b > 0.0)
      v.duration += h * std::max(a, b) / (std::abs(a) + std::abs(b));  // the linear crossing
    if (b > 0.0 && a <= 0.0) ++v.episodes;
    v.continuous_depth = std::max(v.continuous_depth, b);
    interval_max_[i] = std::max(interval_max_[i], b);
    last_[i] = b;
  }
  last_t_ = t;
}

std::vector<ConstraintViolation> ViolationTracker::result() const {
  return {v_.begin(), v_.end()};
}

double ViolationTracker::worst_depth(int* which) const {
  double worst = 0.0;
  int at = -1;
  for (int i = 0; i < XrConstraints::kCount; ++i)
    if (v_[static_cast<std::size_t>(i)].continuous_depth > worst) {
      worst = v_[static_cast<std::size_t>(i)].continuous_depth;
      at = i;
    }
  if (which) *which = at;
  return worst;
}

}  // namespace rmpc::validate
