// PredictedDisc: one stage of a controller's prediction of an object, the disc its axis is
// assumed to be within `stage` samples after the measurement's sample (stage 0: at that sample).
// The simulator checks each against the truth (prediction misses): a controller's guarantee
// holds only while every object stays inside its discs.
#pragma once

#include <Eigen/Core>

namespace rmpc::control {

struct PredictedDisc {
  int id = 0;
  int stage = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // (m)
  double radius = 0.0;                               // (m)
};

}  // namespace rmpc::control
