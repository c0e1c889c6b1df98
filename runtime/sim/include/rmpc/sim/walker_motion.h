// WalkerMotion: a stochastic walker's velocity, an Ornstein-Uhlenbeck process held as constant
// accelerations over steps of `step` seconds: each step's acceleration is
// reversion * (mean_velocity - v) plus a random one uniform over a disc of radius `wander`,
// clipped to the object's top acceleration, and then shortened so that the velocity at the
// step's end stays within its top speed. The draws come from the scenario's seed and the
// object's id, so a run stays a pure function of its scenario and seed.
#pragma once

#include <Eigen/Core>

namespace rmpc::sim {

struct WalkerMotion {
  Eigen::Vector2d mean_velocity = Eigen::Vector2d::Zero();  // (m/s), also the initial velocity
  double reversion = 0.5;                                   // pull toward the mean (1/s)
  double wander = 0.5;                                      // random acceleration (m/s^2)
  double step = 0.5;                                        // acceleration held (s)
};

}  // namespace rmpc::sim
