// StationWatch: tells when an object keeps the arm from a pick or a place, the same way for every
// controller. The station is blocked once the phase clock has been held for kHold seconds in a
// phase bound to it (descending to it, dwelling at it, lifting from it, or moving towards it while
// the object's disc covers the station), with an object the controller names as what holds it.
// It stays blocked, naming that object, until the clock moves on (kResume of phase time either
// way: a rejoin may set it back to where the arm rejoins the plan); a clock that creeps by less
// counts as held.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "rmpc/control/blockage.h"
#include "rmpc/control/nominal_trajectory.h"

namespace rmpc::control {

// What holds the phase clock at a sample: an object and its disc now (its axis and its radius
// grown by the clearance the controller keeps from it).
struct ClockHolder {
  int object = -1;  // -1: none
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;  // (m)
};

class StationWatch {
 public:
  static constexpr double kHold = 1.0;    // (s)
  static constexpr double kResume = 0.2;  // (s of phase time)

  // The station the task is bound for at phase time s, and whether the arm is only moving towards
  // it (approach, transfer); nullopt while returning home.
  struct Bound {
    Phase station;
    bool transit;
  };
  static std::optional<Bound> bound_for(const NominalTrajectory& nominal, double s);

  // One sample at time t, after the controller moved its phase clock to s.
  const std::optional<Blockage>& update(const NominalTrajectory& nominal, double t, double s,
                                        const ClockHolder& holder);
  const std::optional<Blockage>& blocked() const { return blocked_; }

 private:
  std::optional<double> held_since_;  // when the clock stopped at held_at_ (s)
  double held_at_ = 0.0;              // the phase time it stopped at (s)
  std::optional<Blockage> blocked_;
};

}  // namespace rmpc::control
