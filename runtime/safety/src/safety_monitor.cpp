#include "rmpc/safety/safety_monitor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rmpc::safety {
namespace {

using Joints = model::Joints<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Points checked per phase of a path: the sample under the command, then the stop.
constexpr int kPointsPerPhase = 16;
// The stop through a lag is followed until no point of the arm can move more than this (m); that
// much is left as slack.
constexpr double kStopResidual = 0.01;
// The fractions of a command that fails the check tried, in order, before a stop.
constexpr std::array<double, 3> kSlowerScales = {0.5, 0.25, 0.125};

double distance_to_segment(const Eigen::Vector2d& c, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - c).norm();
}

// A lower bound of the distance from the segment a-b to the solid cylinder, signed (negative
// inside): the larger of the horizontal and the vertical gaps, each the least along the segment.
double segment_bound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector2d& c,
                     double r, double h) {
  const double horizontal = distance_to_segment(c, a.head<2>(), b.head<2>()) - r;
  const double vertical = std::min(a.z(), b.z()) - h;
  return std::max(horizontal, vertical);
}

bool finite(const control::ObjectMeasurement& o) {
  return o.position.allFinite() && o.velocity.allFinite() && std::isfinite(o.height) &&
         std::isfinite(o.radius) && std::isfinite(o.age) && o.age >= 0.0 && o.height > 0.0 &&
         o.radius >= 0.0;
}

// The same report again while the object is said to move: a frozen sensor, not news.
bool repeats(const control::ObjectMeasurement& o, const Eigen::Vector2d& position,
             const Eigen::Vector2d& velocity, double height) {
  return o.position == position && o.velocity == velocity && o.height == height &&
         !velocity.isZero();
}

}  // namespace

// Joint configurations at the ends of consecutive intervals, with when each interval ends and
// how far (m) any point of the arm can be from where it is at the interval's end.
struct SafetyMonitor::Path {
  int size = 0;
  std::array<Joints, std::size_t{2} * kPointsPerPhase> q;
  std::array<double, std::size_t{2} * kPointsPerPhase> t_end, slack;
};

SafetyMonitor::SafetyMonitor(const model::LinkLengths& links, double link_radius, double dt,
                             double detection_radius, const MonitorSettings& settings)
    : links_(links),
      link_radius_(link_radius),
      dt_(dt),
      detection_radius_(detection_radius),
      settings_(settings) {
  if (!(dt > 0.0) || !(link_radius >= 0.0) || !(detection_radius > 0.0) ||
      !(settings.object_speed >= 0.0) || !(settings.lag >= 0.0) || !(settings.margin >= 0.0) ||
      !(settings.position_tolerance >= 0.0))
    throw std::invalid_argument(
        "SafetyMonitor: dt and detection_radius must be positive, the link radius and every "
        "setting non-negative");
  // How far a point of the arm can move per radian of each joint: alpha and theta turn the whole
  // arm about the base, beta the last two links about P2, gamma the last about P3.
  const double reach = links.l1 + links.l2 + links.l3;
  lever_ << reach, links.l2 + links.l3, links.l3, reach;
  tracks_.reserve(64);
}

double SafetyMonitor::clearance_bound(const Joints& q, const Eigen::Vector2d& c, double r,
                                      double h) const {
  const model::ArmPoints<double> p = model::arm_points(links_, q);
  const Eigen::Vector3d base = Eigen::Vector3d::Zero();
  const double d = std::min({segment_bound(base, p.p2, c, r, h), segment_bound(p.p2, p.p3, c, r, h),
                             segment_bound(p.p3, p.p4, c, r, h)});
  return d - link_radius_;
}

void SafetyMonitor::take(const control::ObjectMeasurement& o, double t_measured) {
  Track* fits = nullptr;
  Track* oldest = nullptr;
  int held = 0;
  for (Track& k : tracks_) {
    if (k.id != o.id) continue;
    ++held;
    k.reported = true;  // in the detection circle, even if the report is no news
    if (t_measured <= k.t_measured || repeats(o, k.position, k.velocity, k.height)) return;
    const double reach =
        settings_.object_speed * (t_measured - k.t_measured) + settings_.position_tolerance;
    if (!fits && (o.position - k.position).norm() <= reach) fits = &k;
    if (!oldest || k.t_measured < oldest->t_measured) oldest = &k;
  }
  if (!fits) {
    if (held >= 2) {
      fits = oldest;  // neither hypothesis explains the report: the staler one gives way
      fits->reports = 0;
    } else {
      fits = &tracks_.emplace_back();
    }
  }
  const int reports = fits->reports + 1;
  *fits = Track{o.id, o.position, o.velocity, o.height, o.radius, t_measured, reports, true};
  if (reports >= 2) {  // confirmed: the id's other hypothesis was an outlier or is out of date
    const auto kept = static_cast<std::size_t>(fits - tracks_.data());
    for (std::size_t i = tracks_.size(); i-- > 0;)
      if (i != kept && tracks_[i].id == o.id) tracks_.erase(tracks_.begin() + static_cast<long>(i));
  }
}

void SafetyMonitor::update_tracks(const control::Measurement& m) {
  for (Track& k : tracks_) k.reported = false;
  for (const control::ObjectMeasurement& o : m.objects)
    if (finite(o)) take(o, m.t - o.age);
  // An object not measured once its reachable set reaches beyond the detection circle may have
  // left it, and a sensor that works does not see it there: it is forgotten. (A measured velocity
  // cannot tell: its error may exceed a slow walker's speed.)
  std::erase_if(tracks_, [&](const Track& k) {
    const double reach = k.radius + settings_.object_speed * (m.t - k.t_measured);
    return !k.reported && k.position.norm() + reach > detection_radius_;
  });
}

// The arm from joints x with modelled rates rate_ under the command u for one sample, then the
// stop: through the first-order lag r' = (u - r) / lag (exactly u at once for lag = 0).
SafetyMonitor::Path SafetyMonitor::path(const Joints& x, const Joints& u, double t) const {
  Path p;
  const double tau = settings_.lag;
  Joints q_prev = x;
  const auto add = [&](const Joints& q, double t_end, double extra) {
    p.q[p.size] = q;
    p.t_end[p.size] = t_end;
    p.slack[p.size] = lever_.dot((q - q_prev).cwiseAbs()) + extra;
    q_prev = q;
    ++p.size;
  };
  for (int j = 1; j <= kPointsPerPhase; ++j) {
    const double h = dt_ * j / kPointsPerPhase;
    const Joints q = tau > 0.0 ? Joints(x + u * h + (rate_ - u) * tau * (1.0 - std::exp(-h / tau)))
                               : Joints(x + u * h);
    add(q, t + h, 0.0);
  }
  if (!(tau > 0.0)) return p;
  // Coasting from q1 at rates r1, a point of the arm moves at most `travel` more, e^(-s/tau) of it
  // left after s seconds.
  const Joints q1 = q_prev;
  const Joints r1 = u + (rate_ - u) * std::exp(-dt_ / tau);
  const double travel = tau * lever_.dot(r1.cwiseAbs());
  if (travel <= kStopResidual) {
    p.slack[p.size - 1] += travel;
    return p;
  }
  const double window = tau * std::log(travel / kStopResidual);
  for (int j = 1; j <= kPointsPerPhase; ++j) {
    const double s = window * j / kPointsPerPhase;
    add(Joints(q1 + r1 * tau * (1.0 - std::exp(-s / tau))), t + dt_ + s,
        j == kPointsPerPhase ? kStopResidual : 0.0);
  }
  return p;
}

double SafetyMonitor::least_clearance(const Path& p, int j, int* object) const {
  double least = kInf;
  for (const Track& k : tracks_) {
    const double grown = settings_.object_speed * (p.t_end[j] - k.t_measured);
    const double c = clearance_bound(p.q[j], k.position, k.radius + settings_.margin + grown,
                                     k.height + settings_.margin);
    if (c < least) {
      least = c;
      if (object) *object = k.id;
    }
  }
  return least;
}

bool SafetyMonitor::passes(const control::Measurement& m, const Joints& u, const Path& stopping,
                           int* object) const {
  const Path moving = path(m.x, u, m.t);
  for (int j = 0; j < moving.size; ++j) {
    const double c = least_clearance(moving, j, object);
    // Clear even where the arm may be between the checked points; or, where not, clearer (at the
    // checked point) than the arm that stops now.
    if (c - moving.slack[j] <= 0.0 && !(c > least_clearance(stopping, j, nullptr))) return false;
  }
  return true;
}

MonitorVerdict SafetyMonitor::check(const control::Measurement& m, const Joints& u) {
  update_tracks(m);
  MonitorVerdict v;
  v.u = u;
  if (!u.isZero() && !tracks_.empty()) {
    const Path stopping = path(m.x, Joints::Zero(), m.t);
    int object = -1;
    if (!passes(m, u, stopping, &object)) {
      // The command's own direction, slower, before a stop: as the speed-and-separation
      // monitoring of ISO/TS 15066 slows before it stops.
      v.intervened = true;
      v.object = object;
      v.scale = 0.0;
      for (const double s : kSlowerScales)
        if (passes(m, s * u, stopping, nullptr)) {
          v.scale = s;
          break;
        }
      v.u = v.scale * u;
    }
  }
  const double tau = settings_.lag;
  rate_ = tau > 0.0 ? Joints(v.u + (rate_ - v.u) * std::exp(-dt_ / tau)) : v.u;
  return v;
}

}  // namespace rmpc::safety
