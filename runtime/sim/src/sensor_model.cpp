#include "rmpc/sim/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rmpc::sim {

SensorModel::SensorModel(const SensorSettings& settings, const model::DisturbanceSet& bounds,
                         double detection_radius, std::size_t capacity)
    : settings_(settings),
      velocity_bound_(settings.error_scale * bounds.delta_v),
      height_bound_(settings.error_scale * bounds.delta_z),
      detection_radius_(detection_radius),
      capacity_(capacity),
      rng_(settings.seed) {}

namespace {

model::DisturbanceSet scaled(model::DisturbanceSet w, double factor) {
  w.delta_v *= factor;
  w.delta_z *= factor;
  return w;
}

}  // namespace

SensorModel::SensorModel(const Scenario& scenario)
    : SensorModel(scenario.sensor,
                  scaled(scenario.arm.disturbance_set(), scenario.faults.error_factor),
                  scenario.detection_radius, scenario.objects.size()) {}

void SensorModel::measure(double t, const model::Joints<double>& x, std::span<const Cylinder> truth,
                          control::Measurement& out, double extra_delay) {
  out.t = t;
  out.x = x;
  out.objects.clear();
  if (out.objects.capacity() < std::max(capacity_, truth.size()))
    out.objects.reserve(std::max(capacity_, truth.size()));

  last_delay_ = rng_.uniform(settings_.delay_min, settings_.delay_max) + extra_delay;
  for (const Cylinder& c : truth) {
    // Three draws per object and sample, whether it is seen or not.
    const double r = velocity_bound_ * std::sqrt(rng_.unit());
    const double angle = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    const double w_z = height_bound_ * (2.0 * rng_.unit() - 1.0);

    const double seen = std::max(t - last_delay_, c.t_start);
    if (seen > t || !c.present(seen)) continue;
    const Eigen::Vector2d p = c.position(seen);
    if (p.norm() > detection_radius_) continue;
    control::ObjectMeasurement& m = out.objects.emplace_back();
    m.id = c.id;
    m.position = p;
    m.velocity = c.velocity(seen) + Eigen::Vector2d(r * std::cos(angle), r * std::sin(angle));
    m.height = c.height + w_z;
    m.radius = c.radius;
    m.acceleration = c.acceleration_bound();
    m.age = t - seen;
  }
}

}  // namespace rmpc::sim
