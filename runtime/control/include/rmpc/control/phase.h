// Phase: the part of a pick-and-place cycle the nominal trajectory is in. A cycle runs
//   approach (home -> above the pick), descend (-> pick), pick (dwell), lift (-> above the pick),
//   transfer (-> above the place), descend (-> place), place (dwell), lift (-> above the place),
//   return (-> home),
// so descend and lift occur twice in a cycle.
#pragma once

namespace rmpc::control {

enum class Phase {
  kApproach,
  kDescend,
  kPick,
  kLift,
  kTransfer,
  kPlace,
  kReturn,
};

// "approach", "descend", "pick", "lift", "transfer", "place", "return".
const char* phase_name(Phase p);

}  // namespace rmpc::control
