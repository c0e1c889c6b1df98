#include "rmpc/control/measurement_guard.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace rmpc::control {
namespace {

bool finite(const ObjectMeasurement& o) {
  return o.position.allFinite() && o.velocity.allFinite() && std::isfinite(o.height) &&
         std::isfinite(o.radius) && std::isfinite(o.age) && o.age >= 0.0;
}

bool repeated(const ObjectMeasurement& a, const ObjectMeasurement& b) {
  return a.position == b.position && a.velocity == b.velocity && a.height == b.height;
}

}  // namespace

MeasurementGuard::MeasurementGuard(const GuardSettings& settings, std::size_t capacity)
    : settings_(settings) {
  const GuardSettings& s = settings;
  if (!(s.max_speed > 0.0) || !(s.max_age > 0.0) || !(s.predict_limit > 0.0) ||
      !(s.position_tolerance >= 0.0) || !(s.detection_radius > 0.0))
    throw std::invalid_argument(fmt::format(
        "measurement guard: max_speed {}, max_age {}, predict_limit {} and detection_radius {} "
        "must be positive, position_tolerance {} not negative",
        s.max_speed, s.max_age, s.predict_limit, s.detection_radius, s.position_tolerance));
  tracks_.reserve(capacity);
  out_.objects.reserve(capacity);
  events_.reserve(2 * capacity);
}

// Whether o is valid given what is known of the object; records why not.
bool MeasurementGuard::check(Track& tr, const ObjectMeasurement& o, double t) {
  const auto refuse = [&](GuardEventKind kind) {
    events_.push_back(GuardEvent{o.id, kind});
    return false;
  };
  const bool repeat = tr.has_raw && repeated(o, tr.raw);
  tr.raw = o;
  tr.has_raw = true;
  if (!finite(o)) return refuse(GuardEventKind::kNonFinite);
  if (o.age > settings_.max_age) return refuse(GuardEventKind::kTooOld);
  if (repeat) return refuse(GuardEventKind::kStale);
  if (tr.valid && !tr.lost) {
    const double span = std::abs((t - o.age) - (tr.t_last - tr.last.age));
    const double reach = settings_.max_speed * span + settings_.position_tolerance;
    if ((o.position - tr.last.position).norm() > reach)
      return refuse(GuardEventKind::kImpossibleJump);
  }
  return true;
}

void MeasurementGuard::predict(int id, Track& tr, double t) {
  const double since = t - tr.t_last;
  ObjectMeasurement p = tr.last;
  p.age += since;
  const Eigen::Vector2d now = p.position + p.velocity * p.age;
  // Unreported as it may have walked out: gone, not a dropout (its velocity, within its error
  // bound, may point back in, so its prediction alone need not leave).
  const bool at_edge = !tr.predicting && !tr.reported &&
                       tr.last.position.norm() + settings_.max_speed * (tr.last.age + since) >=
                           settings_.detection_radius;
  if (at_edge || now.norm() > settings_.detection_radius) {
    tr.valid = tr.predicting = false;  // gone out of sight: forgotten
    return;
  }
  tr.predicting = true;
  p.radius += settings_.max_speed * since;
  out_.objects.push_back(p);
  events_.push_back(GuardEvent{id, GuardEventKind::kPredicted});
  if (since > settings_.predict_limit) {
    tr.lost = true;
    stop_ = StopCause::kObjectLost;
  }
}

const Measurement& MeasurementGuard::filter(const Measurement& m) {
  out_.t = m.t;
  out_.x = m.x;
  out_.objects.clear();
  events_.clear();
  stop_ = StopCause::kNone;
  for (Track& tr : tracks_) tr.fresh = tr.reported = false;
  bool never_valid = false;
  for (const ObjectMeasurement& o : m.objects) {
    if (o.id < 0) continue;
    const auto id = static_cast<std::size_t>(o.id);
    if (id >= tracks_.size()) tracks_.resize(id + 1);
    Track& tr = tracks_[id];
    tr.reported = true;
    if (!check(tr, o, m.t)) {
      never_valid = never_valid || !tr.valid;
      continue;
    }
    tr.valid = true;
    tr.lost = tr.predicting = false;
    tr.fresh = true;
    tr.last = o;
    tr.t_last = m.t;
    out_.objects.push_back(o);
  }
  for (std::size_t id = 0; id < tracks_.size(); ++id)
    if (tracks_[id].valid && !tracks_[id].fresh) predict(static_cast<int>(id), tracks_[id], m.t);
  if (never_valid) stop_ = StopCause::kNeverValid;
  return out_;
}

}  // namespace rmpc::control
