// SensorModel: what the arm's sensor reports of the scenario's truth (Sec. IV-A, eq. 20). Each
// sample takes one frame, `delay` seconds old, with the delay drawn in [delay_min, delay_max]
// (time-varying); every object present then inside the detection circle is reported with its
// position of that moment, its velocity plus an error w_v of norm at most error_scale * delta_v
// (uniform over the disc) and its height plus an error w_z with |w_z| <= error_scale * delta_z
// (uniform), its radius exactly and age = the delay. An object younger than the delay is
// reported as first seen. The draws depend on the seed only, not on which objects are seen.
#pragma once

#include <cstddef>
#include <span>

#include "rmpc/control/measurement.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/disturbance_set.h"
#include "rmpc/sim/cylinder.h"
#include "rmpc/sim/random_stream.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

class SensorModel {
 public:
  // bounds: the arm's W (delta_v, delta_z); capacity: objects to reserve room for.
  SensorModel(const SensorSettings& settings, const model::DisturbanceSet& bounds,
              double detection_radius, std::size_t capacity);
  // The scenario's sensor, arm bounds (times [faults] error_factor), detection circle and
  // objects.
  explicit SensorModel(const Scenario& scenario);

  // The measurement at time t with the arm at x, from a frame extra_delay seconds older than
  // the delay drawn (an injected late frame). out.objects is refilled in place: it does not
  // allocate when it already holds room for `capacity` objects (its reserve is kept).
  void measure(double t, const model::Joints<double>& x, std::span<const Cylinder> truth,
               control::Measurement& out, double extra_delay = 0.0);

  double velocity_error_bound() const { return velocity_bound_; }  // error_scale * delta_v
  double height_error_bound() const { return height_bound_; }      // error_scale * delta_z
  double last_delay() const { return last_delay_; }                // of the latest frame (s)

 private:
  SensorSettings settings_;
  double velocity_bound_;
  double height_bound_;
  double detection_radius_;
  std::size_t capacity_;
  double last_delay_ = 0.0;
  RandomStream rng_;
};

}  // namespace rmpc::sim
