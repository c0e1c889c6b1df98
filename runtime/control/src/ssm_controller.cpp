#include "rmpc/control/ssm_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "rmpc/control/arm_footprint.h"

namespace rmpc::control {
namespace {

constexpr double kMinRadius = 0.5;  // |rho| floor when turning a velocity into a base rate (m)

}  // namespace

SsmController::SsmController(const config::ArmConfig& arm, NominalTrajectory trajectory,
                             const SsmParameters& params, const SsmTracking& tracking,
                             const std::optional<GuardSettings>& guard)
    : arm_(arm),
      trajectory_(std::move(trajectory)),
      params_(params),
      tracking_(tracking),
      distance_(std::numeric_limits<double>::infinity()),
      tracker_(arm.delta_v, arm.dt, kGuardCapacity, params.track_objects) {
  if (!(params.r3 > 0.0) || !(params.r2 >= params.r3))
    throw std::invalid_argument(
        fmt::format("ssm controller: radii must satisfy 0 < r3 <= r2, got r3 = {}, r2 = {}",
                    params.r3, params.r2));
  if (!(params.slow_factor > 0.0 && params.slow_factor <= 1.0))
    throw std::invalid_argument(
        fmt::format("ssm controller: slow factor {} is not in (0, 1]", params.slow_factor));
  if (!(params.repulsive_gain >= 0.0) || !(tracking.gain >= 0.0) || !(tracking.tolerance > 0.0))
    throw std::invalid_argument(fmt::format(
        "ssm controller: repulsive gain {} and tracking gain {} must be >= 0, tolerance {} > 0",
        params.repulsive_gain, tracking.gain, tracking.tolerance));
  if (guard) guard_.emplace(*guard, kGuardCapacity);
  predictions_.reserve(kGuardCapacity);
}

Command SsmController::step(const Measurement& m) {
  Command cmd = sample(m);
  if (!done_) cmd.blocked = watch_.update(trajectory_, m.t, s_, holder_);
  return cmd;
}

Command SsmController::sample(const Measurement& m) {
  const double duration = trajectory_.duration();
  if (done_ || (s_ >= duration && (m.x - trajectory_.final_state()).lpNorm<Eigen::Infinity>() <=
                                      tracking_.tolerance)) {
    done_ = true;
    Command cmd;
    cmd.mode = Mode::kNominal;
    return cmd;
  }
  predictions_.clear();
  holder_ = ClockHolder{};
  if (!guard_) {
    Command cmd = decide(tracker_.update(m));
    cmd.predictions = predictions_;
    return cmd;
  }
  const Measurement& checked = guard_->filter(m);
  Command cmd;
  if (const StopCause cause = guard_->stop(); cause != StopCause::kNone) {
    cmd.mode = Mode::kStopped;  // u = 0, s frozen
    cmd.stop_cause = cause;
  } else {
    cmd = decide(tracker_.update(checked));
  }
  cmd.guard_events = guard_->events();
  cmd.predictions = predictions_;
  return cmd;
}

Command SsmController::decide(const Measurement& m) {
  Command cmd;
  const double duration = trajectory_.duration();

  // The separation from each object, predicted to now, and the repulsion of those in the band.
  const model::ArmPoints<double> arm = model::arm_points(arm_.links, m.x);
  const Eigen::Vector2d pr = arm.p4.head<2>();
  double d_min = std::numeric_limits<double>::infinity();
  Eigen::Vector2d push = Eigen::Vector2d::Zero();  // (m/s)
  ClockHolder nearest_object;
  for (const ObjectMeasurement& o : m.objects) {
    const Eigen::Vector2d ph = o.position + o.velocity * o.age;
    // Where the measurement allows it to be now; r3 is the margin for the rest.
    // With the object's acceleration bound, d is measured to the edge of the disc a_max age^2 / 2
    // about the prediction (a_max = 0: the paper's baseline).
    const double drift = o.acceleration * o.age * o.age / 2.0;
    predictions_.push_back(PredictedDisc{o.id, 0, ph, o.velocity_bound * o.age + drift});
    const FootprintDistance nearest = footprint_distance(arm, ph);
    const Eigen::Vector2d away = nearest.nearest - ph;
    const double centre = nearest.distance;
    const double d = o.acceleration > 0.0 ? centre - o.radius - drift : centre - o.radius;
    if (d < d_min) nearest_object = ClockHolder{o.id, ph, o.radius + drift + params_.r3};
    d_min = std::min(d_min, d);
    if (d >= params_.r3 && d <= params_.r2 && centre > 0.0)
      push += params_.repulsive_gain / (d * d) * (away / centre);
  }
  distance_ = d_min;

  if (d_min < params_.r3) {
    cmd.mode = Mode::kStopped;  // u = 0, s frozen
    cmd.stop_cause = StopCause::kCriticalRegion;
    holder_ = nearest_object;
    return cmd;
  }
  const bool slowed = d_min <= params_.r2;
  const double factor = slowed ? params_.slow_factor : 1.0;

  model::Joints<double> u = factor * trajectory_.u(s_) + tracking_.gain * (trajectory_.x(s_) - m.x);
  const auto& rates = arm_.rate_bounds;
  if (slowed) {
    const double theta = m.x[3];
    const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d tangent(-radial.y(), radial.x());
    const double rho = pr.dot(radial);
    const double rho_safe = rho >= 0.0 ? std::max(rho, kMinRadius) : std::min(rho, -kMinRadius);
    u[3] += rates.theta.clamp(push.dot(tangent) / rho_safe);
  }
  const auto lo = rates.lower(), hi = rates.upper();
  cmd.u = u.cwiseMax(lo).cwiseMin(hi);
  cmd.mode = slowed ? Mode::kSlowed : Mode::kNominal;
  s_ = std::min(s_ + factor * arm_.dt, duration);
  return cmd;
}

int SsmController::cycles_done() const {
  const int cycles = trajectory_.cycles();
  return done_ ? cycles : std::min(trajectory_.cycles_completed(s_), cycles - 1);
}

}  // namespace rmpc::control
