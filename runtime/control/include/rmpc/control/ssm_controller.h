// SsmController: the speed-and-separation baseline of the paper (eqs. 28-30, after Zeng et al.
// 2013), which follows the nominal trajectory by its phase clock s and slows down or stops by
// the separation from the objects.
//
// Each sample, every measured object is predicted to the present, p_h = position + velocity * age
// (from its track, ObjectTracker, unless SsmParameters::track_objects is off),
// and d = |p_r - p_h| - radius is the horizontal (2-D) distance from the arm to the object's
// surface, p_r the nearest point of the links' projection on the floor (ArmFootprint, from the
// measured joints). The paper measures d to the end effector P4 alone; then an object passing
// under L2 while P4 is away goes unseen and is hit, so the baseline here watches the whole arm,
// as the RMPC does, and the comparison is of speed alone. The nearest object's d picks the region:
//  - safe, d > R2: nominal speed, s advances by dt, mode kNominal;
//  - active, R3 <= d <= R2: reduced speed, s advances by slow_factor dt, mode kSlowed, and the
//    repulsive term of eq. (29) is added: each object in the band pushes the end effector away
//    with the velocity F = k (p_r - p_h) / (|p_r - p_h| d^2), of magnitude k / d^2, away from the
//    object (the paper writes F = -k (p_r - p_h) / |p_r - p_h|^3, minus the gradient of the
//    potential k / |p_r - p_h|, which points away; d is measured to the surface here). Only the
//    base can move the end effector sideways, so F becomes the base rate F . e_t / rho, its
//    component along the tangent e_t = (-sin theta, cos theta) over P4's signed horizontal
//    radius rho (|rho| >= 0.5 m), clamped to theta's rate bounds;
//  - critical, d < R3: stop, u = 0, s frozen, mode kStopped.
// Outside the critical region the command is
//   u = factor u_nom(s) + K_track (x_nom(s) - x) + repulsion,   clamped to the rate bounds,
// so the arm returns to the trajectory once pushed off it. The task is done once s has reached
// the end and the arm is at the final state within the tolerance; then u = 0. With a guard,
// every measurement passes a MeasurementGuard first, as in the RMPC: the baseline keeps its
// distance to what it accepts and predicts, and stops with the guard's cause when the guard finds
// the prediction unsound.
//
// A pick or a place the nearest object keeps the arm from (StationWatch: the phase clock frozen by
// it in the critical region) is reported in Command::blocked. The arm waits where it stopped, r3
// from the object, and goes on along the trajectory once the object is beyond r3.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/command.h"
#include "rmpc/control/controller.h"
#include "rmpc/control/guard_settings.h"
#include "rmpc/control/measurement.h"
#include "rmpc/control/measurement_guard.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/object_tracker.h"
#include "rmpc/control/predicted_disc.h"
#include "rmpc/control/ssm_parameters.h"
#include "rmpc/control/station_watch.h"

namespace rmpc::control {

struct SsmTracking {
  double gain = 2.0;        // K_track (1/s)
  double tolerance = 0.01;  // |x - x_final|_inf at which the task is done (rad)
};

class SsmController final : public Controller {
 public:
  // Throws std::invalid_argument for parameters out of range (r3 <= 0, r2 < r3, slow_factor not
  // in (0, 1], a negative gain).
  SsmController(const config::ArmConfig& arm, NominalTrajectory trajectory,
                const SsmParameters& params, const SsmTracking& tracking = {},
                const std::optional<GuardSettings>& guard = std::nullopt);

  std::string_view name() const override { return "ssm"; }
  Command step(const Measurement& m) override;
  int cycles_done() const override;
  bool task_done() const override { return done_; }

  const NominalTrajectory& trajectory() const { return trajectory_; }
  // The phase clock s (s) and the last sample's nearest surface distance d (m, +inf with no
  // object).
  double phase_time() const { return s_; }
  double distance() const { return distance_; }
  const std::optional<Blockage>& blocked() const { return watch_.blocked(); }

 private:
  Command sample(const Measurement& m);  // one sample, before the station watch
  Command decide(const Measurement& m);

  config::ArmConfig arm_;
  NominalTrajectory trajectory_;
  SsmParameters params_;
  SsmTracking tracking_;
  double s_ = 0.0;
  double distance_;
  bool done_ = false;
  std::optional<MeasurementGuard> guard_;
  ObjectTracker tracker_;                   // between the guard (if any) and decide()
  std::vector<PredictedDisc> predictions_;  // this sample's, stage 0 of every object
  ClockHolder holder_;                      // the object that stopped the arm, if any
  StationWatch watch_;
};

}  // namespace rmpc::control
