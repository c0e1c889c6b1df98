#include "rmpc/sim/fault_injector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace rmpc::sim {
namespace {

// The stream of sensor_seed the faults draw from (0 is the sensor's own, via its seed).
constexpr std::uint64_t kFaultStream = 7;

}  // namespace

FaultInjector::FaultInjector(const FaultSettings& faults, std::uint64_t sensor_seed,
                             std::size_t objects, double dt)
    : faults_(faults),
      dt_(dt),
      rng_(derived_seed(sensor_seed, kFaultStream)),
      dropout_left_(objects, 0),
      frozen_left_(objects, 0),
      last_(objects),
      has_last_(objects, 0),
      draws_(8 * objects, 0.0) {
  std::sort(faults_.dropout.times.begin(), faults_.dropout.times.end());
}

double FaultInjector::extra_delay(double t, std::vector<RunEvent>& events) {
  if (!(rng_.unit() < faults_.late.rate)) return 0.0;
  events.push_back(RunEvent{t, -1, RunEventKind::kLate, {}});
  return faults_.late.extra;
}

bool FaultInjector::dropped(int id) const {
  return all_dropout_left_ > 0 || dropout_left_[static_cast<std::size_t>(id)] > 0;
}

void FaultInjector::apply(control::Measurement& m, std::vector<RunEvent>& events) {
  const double t = m.t;
  const FaultSettings& f = faults_;
  // A dropout begins at random, or at the first sample at or after a listed time.
  bool begin = rng_.unit() < f.dropout.rate;
  const auto& times = f.dropout.times;
  while (next_time_ < times.size() && times[next_time_] <= t + 1e-9 * dt_) {
    begin = true;
    ++next_time_;
  }
  if (begin && f.dropout.object < 0) all_dropout_left_ = f.dropout.samples;
  if (begin && f.dropout.object >= 0)
    dropout_left_[static_cast<std::size_t>(f.dropout.object)] = f.dropout.samples;
  if (begin) events.push_back(RunEvent{t, f.dropout.object, RunEventKind::kDropout, {}});

  // Eight draws per object, seen or not, then the reports in their order.
  for (double& v : draws_) v = rng_.unit();
  std::size_t kept = 0;
  for (std::size_t j = 0; j < m.objects.size(); ++j) {
    control::ObjectMeasurement o = m.objects[j];
    const int oid = o.id;
    if (oid < 0 || static_cast<std::size_t>(oid) >= last_.size()) {
      m.objects[kept++] = o;  // not one of the scenario's: left as it is
      continue;
    }
    const auto id = static_cast<std::size_t>(oid);
    const double* u = &draws_[8 * id];
    if (dropped(oid)) continue;
    if (u[0] < f.missed_rate) {
      events.push_back(RunEvent{t, oid, RunEventKind::kMissed, {}});
      continue;
    }
    if (has_last_[id] && (frozen_left_[id] > 0 || u[1] < f.frozen.rate)) {
      if (frozen_left_[id] == 0) {
        frozen_left_[id] = f.frozen.samples;
        events.push_back(RunEvent{t, oid, RunEventKind::kFrozen, {}});
      }
      --frozen_left_[id];
      m.objects[kept++] = last_[id];  // the previous report, bit for bit
      continue;
    }
    if (f.position_noise > 0.0) {
      const double r = f.position_noise * std::sqrt(u[6]);
      const double a = 2.0 * std::numbers::pi * u[7];
      o.position += Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    }
    if (u[4] < f.outlier.rate) {
      const double a = 2.0 * std::numbers::pi * u[5];
      o.position += f.outlier.distance * Eigen::Vector2d(std::cos(a), std::sin(a));
      events.push_back(RunEvent{t, oid, RunEventKind::kOutlier, {}});
    }
    if (u[2] < f.invalid_rate) {
      o.position.x() = u[3] < 0.5 ? std::numeric_limits<double>::quiet_NaN()
                                  : std::numeric_limits<double>::infinity();
      events.push_back(RunEvent{t, oid, RunEventKind::kInvalid, {}});
    }
    last_[id] = o;
    has_last_[id] = 1;
    m.objects[kept++] = o;
  }
  m.objects.resize(kept);

  for (int i = 0; i < 4; ++i) m.x[i] += f.plant.joint_noise * (2.0 * rng_.unit() - 1.0);
  if (all_dropout_left_ > 0) --all_dropout_left_;
  for (int& left : dropout_left_) left = std::max(0, left - 1);
}

}  // namespace rmpc::sim
