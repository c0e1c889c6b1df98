#include "rmpc/control/object_tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace rmpc::control {
namespace {

struct Disc {
  Eigen::Vector2d centre;
  double radius;
};

// Discs closer than this to touching still meet (m/s): rounding in their centres.
constexpr double kMeetTolerance = 1e-12;

// A disc holding the intersection of a and b (the smallest of a, b and the disc about the lens's
// chord that holds the lens), or none when they do not meet.
std::optional<Disc> intersect(const Disc& a, const Disc& b) {
  const Eigen::Vector2d delta = b.centre - a.centre;
  const double d = delta.norm();
  if (!(d <= a.radius + b.radius + kMeetTolerance)) return std::nullopt;
  if (d + b.radius <= a.radius) return b;
  if (d + a.radius <= b.radius) return a;
  // Here d > 0. The chord is x along the axis from a's centre, of half-length h; the lens's
  // farthest points from the chord's middle are its ends or the two arcs' apexes on the axis.
  const double x = (a.radius * a.radius - b.radius * b.radius + d * d) / (2.0 * d);
  const double h = std::sqrt(std::max(0.0, a.radius * a.radius - x * x));
  const double apex = std::max(a.radius - x, x - (d - b.radius));
  const Disc lens{a.centre + x * delta / d, std::max(h, apex)};
  const Disc& small = a.radius <= b.radius ? a : b;
  return lens.radius < small.radius ? lens : small;
}

bool finite(const ObjectMeasurement& o, double t) {
  return std::isfinite(t) && std::isfinite(o.age) && o.position.allFinite() &&
         o.velocity.allFinite();
}

}  // namespace

ObjectTracker::ObjectTracker(double velocity_error, double sample_time, std::size_t capacity,
                             bool tracked)
    : velocity_error_(velocity_error), sample_time_(sample_time), tracked_(tracked) {
  if (!(velocity_error >= 0.0) || !(sample_time > 0.0))
    throw std::invalid_argument(fmt::format(
        "object tracker: velocity error {} m/s must be >= 0 and sample time {} s positive",
        velocity_error, sample_time));
  tracks_.reserve(capacity);
  out_.objects.reserve(capacity);
}

bool ObjectTracker::restarted(int id) const {
  return id >= 0 && static_cast<std::size_t>(id) < tracks_.size() &&
         tracks_[static_cast<std::size_t>(id)].restarted;
}

void ObjectTracker::restart(Track& tr, const ObjectMeasurement& o, double stamp) const {
  tr.known = tr.restarted = true;
  tr.frames[0] = Frame{stamp, o.position};
  tr.count = 1;
  tr.latest = 0;
  tr.velocity = o.velocity;
  tr.velocity_radius = velocity_error_;
}

bool ObjectTracker::advance(Track& tr, const ObjectMeasurement& o, double stamp,
                            double a_max) const {
  const double since = stamp - tr.frames[tr.latest].stamp;
  std::optional<Disc> v = intersect(Disc{o.velocity, velocity_error_},
                                    Disc{tr.velocity, tr.velocity_radius + a_max * since});
  for (std::size_t j = 0; j < tr.count && v; ++j) {
    const Frame& f = tr.frames[j];
    const double span = stamp - f.stamp;
    v = intersect(*v, Disc{(o.position - f.position) / span,
                           0.5 * a_max * span + 2.0 * kPositionTolerance / span});
  }
  if (!v) return false;
  tr.latest = (tr.latest + 1) % kWindow;
  tr.frames[tr.latest] = Frame{stamp, o.position};
  tr.count = std::min(tr.count + 1, kWindow);
  tr.velocity = v->centre;
  tr.velocity_radius = v->radius;
  return true;
}

ObjectMeasurement ObjectTracker::estimate(const ObjectMeasurement& o, double t) {
  const double a_max = o.acceleration;
  ObjectMeasurement e = o;
  e.velocity_bound = velocity_error_;
  if (!tracked_ || o.id < 0 || !finite(o, t) || !(a_max >= 0.0)) return e;
  const auto id = static_cast<std::size_t>(o.id);
  if (id >= tracks_.size()) tracks_.resize(id + 1);
  Track& tr = tracks_[id];
  const double stamp = t - o.age;
  // A report at the next sample continues the track (within half a sample, for rounding).
  const bool continued = tr.known && t - tr.last_seen <= 1.5 * sample_time_;
  tr.restarted = false;
  if (!continued || (stamp > tr.frames[tr.latest].stamp && !advance(tr, o, stamp, a_max)))
    restart(tr, o, stamp);
  tr.last_seen = t;
  const Frame& latest = tr.frames[tr.latest];
  e.position = latest.position;
  e.age = t - latest.stamp;
  e.velocity = tr.velocity;
  e.velocity_bound = tr.velocity_radius;
  return e;
}

const Measurement& ObjectTracker::update(const Measurement& m) {
  out_.t = m.t;
  out_.x = m.x;
  out_.objects.clear();
  for (const ObjectMeasurement& o : m.objects) out_.objects.push_back(estimate(o, m.t));
  return out_;
}

}  // namespace rmpc::control
