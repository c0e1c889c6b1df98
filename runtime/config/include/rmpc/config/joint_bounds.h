// JointBounds: one Interval per joint in the model's order (alpha, beta, gamma, theta), used for
// the joint bounds (rad) and for the rate bounds (rad/s) of an ArmConfig.
#pragma once

#include <array>

#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/interval.h"

namespace rmpc::config {

using model::Interval;

struct JointBounds {
  Interval alpha;
  Interval beta;
  Interval gamma;
  Interval theta;

  // The bounds as joint vectors, for the NLP's variable bounds.
  model::Joints<double> lower() const {
    return model::Joints<double>(alpha.lower, beta.lower, gamma.lower, theta.lower);
  }
  model::Joints<double> upper() const {
    return model::Joints<double>(alpha.upper, beta.upper, gamma.upper, theta.upper);
  }
  std::array<Interval, 4> as_array() const { return {alpha, beta, gamma, theta}; }
};

}  // namespace rmpc::config
