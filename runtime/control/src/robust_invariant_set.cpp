#include "rmpc/control/robust_invariant_set.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "rmpc/model/feasible_set.h"

namespace rmpc::control {
namespace {

constexpr double kEps = 1e-9;
constexpr int kMaxGrid = 65;

// Samples needed to move a joint from v to w at its rate bounds (the side it moves towards);
// +inf when that side's bound is 0 and the joint must move.
double samples_between(double v, double w, const model::Interval& rate, double dt) {
  const double delta = w - v;
  if (std::abs(delta) <= kEps) return 0.0;
  const double limit = delta > 0.0 ? rate.upper : -rate.lower;
  if (!(limit > 0.0)) return std::numeric_limits<double>::infinity();
  return std::ceil(std::abs(delta) / (limit * dt) - kEps);
}

// alpha, beta and gamma, the joints that move in the arm's plane.
std::array<model::Interval, 3> planar(const config::JointBounds& b) {
  return {b.alpha, b.beta, b.gamma};
}

}  // namespace

RobustInvariantSet::RobustInvariantSet(const config::ArmConfig& arm,
                                       const RobustInvariantSetParameters& params)
    : arm_(arm), params_(params) {
  if (!(params.detection_radius >= 0.0) || !(params.object_height >= 0.0) ||
      !(params.object_speed >= 0.0) || !(params.object_radius >= 0.0) ||
      !(params.clearance >= 0.0) || !(params.object_acceleration >= 0.0))
    throw std::invalid_argument(
        "robust invariant set: detection radius, object height, speed, radius and clearance "
        "must be >= 0");
  if (!(params.retract_radius >= 0.0))
    throw std::invalid_argument("robust invariant set: the retract radius must be >= 0");
  if (params.grid < 2 || params.grid > kMaxGrid)
    throw std::invalid_argument(
        fmt::format("robust invariant set: grid {} is not in [2, {}]", params.grid, kMaxGrid));

  const double speed = params.object_speed + arm.delta_v;
  const double path = std::max(0.0, params.detection_radius - arm.r_arm - params.object_radius);
  const double a = params.object_acceleration;
  if (a > 0.0)  // the root of speed T + a T^2 / 2 = path, in the form that does not cancel
    warning_time_ = 2.0 * path / (speed + std::sqrt(speed * speed + 2.0 * a * path));
  else
    warning_time_ = speed > 0.0 ? path / speed : std::numeric_limits<double>::infinity();
  const double steps = std::floor(warning_time_ / arm.dt + kEps);
  available_steps_ = steps >= arm.horizon ? arm.horizon : static_cast<int>(steps);
  required_height_ = std::max(arm.z_min, params.object_height + arm.delta_z + params.clearance);
}

bool RobustInvariantSet::in_feasible_set(const Joints& x) const {
  const model::FeasibleSet xs = arm_.feasible_set();
  for (std::size_t i = 0; i < 4; ++i) {
    const double v = x[static_cast<Eigen::Index>(i)];
    if (!(v >= xs.joints[i].lower - kEps && v <= xs.joints[i].upper + kEps)) return false;
  }
  const Eigen::Vector3d p4 = model::end_effector(arm_.links, x);
  return model::reach_residual(p4, xs.reach_radius) <= kEps &&
         model::floor_residual(p4, xs.floor) <= kEps &&
         model::ceiling_residual(p4, xs.ceiling) <= kEps;
}

// A grid search over alpha, beta, gamma (theta fixed). The planar coordinates of P3 and P4 are
// sums of per-joint terms, so each grid line's terms are computed once.
bool RobustInvariantSet::safe_within(const Joints& x, int n, Joints* witness) const {
  const auto& L = arm_.links;
  const auto bounds = planar(arm_.joint_bounds), rates = planar(arm_.rate_bounds);
  const double rho0 = -L.l1 * std::sin(x[0]) + L.l2 * std::cos(x[1]) + L.l3 * std::sin(x[2]);
  const double z_req = required_height_ - kEps;
  const double z_top = arm_.z_max + kEps, r_max = arm_.r_arm + kEps, rho_min = rho0 - kEps;
  const double z_floor = arm_.z_min - kEps, r_safe = params_.retract_radius + kEps;
  const bool retract = params_.retract_radius > 0.0;

  struct Line {
    std::array<double, kMaxGrid> q, h, z;  // joint value, horizontal and vertical term
    std::size_t count = 0;
  };
  std::array<Line, 3> lines;
  for (std::size_t i = 0; i < 3; ++i) {
    const double v = x[static_cast<Eigen::Index>(i)];
    const double lo = std::max(bounds[i].lower, v + n * arm_.dt * std::min(0.0, rates[i].lower));
    const double hi = std::min(bounds[i].upper, v + n * arm_.dt * std::max(0.0, rates[i].upper));
    if (lo > hi + kEps) return false;
    Line& line = lines[i];
    line.count = hi - lo <= kEps ? 1 : static_cast<std::size_t>(params_.grid);
    for (std::size_t j = 0; j < line.count; ++j) {
      const double q = line.count == 1 ? std::clamp(v, lo, hi)
                                       : lo + (hi - lo) * static_cast<double>(j) /
                                                  static_cast<double>(line.count - 1);
      line.q[j] = q;
      switch (i) {
        case 0:  // P2 = L1 (-sin alpha, cos alpha)
          line.h[j] = -L.l1 * std::sin(q);
          line.z[j] = L.l1 * std::cos(q);
          break;
        case 1:  // P3 - P2 = L2 (cos beta, sin beta)
          line.h[j] = L.l2 * std::cos(q);
          line.z[j] = L.l2 * std::sin(q);
          break;
        default:  // P4 - P3 = L3 (sin gamma, -cos gamma)
          line.h[j] = L.l3 * std::sin(q);
          line.z[j] = -L.l3 * std::cos(q);
          break;
      }
    }
  }
  const Line &la = lines[0], &lb = lines[1], &lg = lines[2];
  for (std::size_t a = 0; a < la.count; ++a) {
    const bool in2 = std::abs(la.h[a]) <= r_safe;
    for (std::size_t b = 0; b < lb.count; ++b) {
      const double r3 = la.h[a] + lb.h[b], z3 = la.z[a] + lb.z[b];
      const bool elbow_up = !params_.lift_elbow || z3 >= z_req;
      const bool in3 = retract && in2 && std::abs(r3) <= r_safe;
      if (!elbow_up && !in3) continue;
      for (std::size_t g = 0; g < lg.count; ++g) {
        const double r4 = r3 + lg.h[g], z4 = z3 + lg.z[g];
        if (z4 < z_floor || z4 > z_top || std::abs(r4) > r_max) continue;
        const bool lifted = elbow_up && z4 >= z_req && r4 >= rho_min;
        const bool retracted = in3 && std::abs(r4) <= r_safe;
        if (!lifted && !retracted) continue;
        if (witness) *witness = Joints(la.q[a], lb.q[b], lg.q[g], x[3]);
        return true;
      }
    }
  }
  return false;
}

std::optional<RobustInvariantSet::Escape> RobustInvariantSet::escape(const Joints& x) const {
  Escape e{0, x};
  if (safe_within(x, 0, &e.target)) return e;
  // Enough samples to reach every joint's whole range; nothing within it: no safe state.
  const auto bounds = planar(arm_.joint_bounds), rates = planar(arm_.rate_bounds);
  double full = 1.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double v = x[static_cast<Eigen::Index>(i)];
    for (const double end : {bounds[i].lower, bounds[i].upper}) {
      const double need = samples_between(v, end, rates[i], arm_.dt);
      if (std::isfinite(need)) full = std::max(full, need);
    }
  }
  int lo = 0, hi = static_cast<int>(full);
  if (!safe_within(x, hi, &e.target)) return std::nullopt;
  while (hi - lo > 1) {  // nothing found within lo samples, e.target within hi
    const int mid = lo + (hi - lo) / 2;
    Joints y;
    if (safe_within(x, mid, &y)) {
      hi = mid;
      e.target = y;
    } else {
      lo = mid;
    }
  }
  e.steps = hi;
  return e;
}

std::optional<int> RobustInvariantSet::steps_to_safety(const Joints& x) const {
  const std::optional<Escape> e = escape(x);
  if (!e) return std::nullopt;
  return e->steps;
}

std::optional<RobustInvariantSet::Joints> RobustInvariantSet::safe_configuration(
    const Joints& x) const {
  const std::optional<Escape> e = escape(x);
  if (!e) return std::nullopt;
  return e->target;
}

bool RobustInvariantSet::contains(const Joints& x, int k) const {
  if (k < 0 || !in_feasible_set(x)) return false;
  const std::optional<int> n = steps_to_safety(x);
  return n && *n <= available_steps_ - k;
}

std::optional<double> RobustInvariantSet::first_exit(const NominalTrajectory& trajectory) const {
  const int per_cycle =
      static_cast<int>(std::lround(trajectory.cycle_duration() / trajectory.dt()));
  const int last = std::min(trajectory.sample_count() - 1, std::max(per_cycle, 0));
  for (int k = 0; k <= last; ++k)
    if (!contains(trajectory.sample(k))) return k * trajectory.dt();
  return std::nullopt;
}

}  // namespace rmpc::control
