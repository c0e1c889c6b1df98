// DrawnMotion: how the objects drawn by [random] move ([random.motion]; without it they walk
// their straight lines). Each drawn object's line is drawn as it is without one, then:
//  - kWalker: a stochastic walker (WalkerMotion) whose mean velocity is the line's;
//  - kStopAndGo: walks the line from rest, stops at its point nearest the base for a pause
//    drawn in [pause_min, pause_max], and walks on to where the line leaves the detection
//    circle (corners and starts at top_acceleration), leaving when it gets there;
//  - kCart: drives the line from rest in `legs` equal legs at the line's speed, braking to a
//    stop at the end of each (an aisle's crossings) and leaving at the last; speeds up and
//    brakes at top_acceleration;
//  - kApproach, kKeepAway: a reactive object (ObjectReaction) walking the line's velocity.
// The top speed of all is [random]'s largest speed; the extra draws come from streams of the
// seed of their own, so the lines are those of the same seed without a motion.
#pragma once

namespace rmpc::sim {

enum class DrawnMotionKind { kWalker, kStopAndGo, kCart, kApproach, kKeepAway };

inline constexpr int kMaxCartLegs = 20;

struct DrawnMotion {
  DrawnMotionKind kind = DrawnMotionKind::kWalker;
  double top_acceleration = 1.0;            // (m/s^2)
  double reversion = 0.5;                   // kWalker (1/s)
  double wander = 0.5;                      // kWalker (m/s^2)
  double step = 0.5;                        // kWalker (s)
  double pause_min = 0.0, pause_max = 0.0;  // kStopAndGo (s)
  int legs = 1;                             // kCart, in [1, kMaxCartLegs]
  double distance = 1.0;                    // kApproach, kKeepAway (m)
};

}  // namespace rmpc::sim
