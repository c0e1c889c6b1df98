// ObjectReaction: how an object reacts to the arm, sample by sample (the simulator steps it from
// the arm's state; every other object is a pure function of time):
//  - kKeepAway: walks its velocity while its edge is `distance` or more from the links'
//    footprint on the floor, and straight away from the footprint's nearest point at its top
//    speed while it is closer (so one walking at the arm hovers about the distance);
//  - kApproach: walks toward the footprint's nearest point, braking so as to stop with its edge
//    `distance` from it, and stays there (it walks on when the arm moves away, never backs off).
// Each sample it picks the velocity it wants at the sample's end, within top_speed and at most
// top_acceleration * dt from its velocity now, and reaches it at a constant acceleration.
#pragma once

#include <Eigen/Core>

namespace rmpc::sim {

enum class ReactionKind { kNone, kKeepAway, kApproach };

struct ObjectReaction {
  ReactionKind kind = ReactionKind::kNone;
  double distance = 1.0;                           // (m) edge to the links' footprint
  Eigen::Vector2d walk = Eigen::Vector2d::Zero();  // kKeepAway: its velocity when unhindered
};

}  // namespace rmpc::sim
