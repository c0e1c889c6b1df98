// TimeLost: the time a run loses to its objects, against the same task with none. The task's
// time with no objects is that of the scenario with its objects removed (without_objects), run
// once per scenario and controller: sensor errors and delays touch only the objects, so it does
// not depend on the seed. The RMPC's time lost over the baseline's (lost_ratio) is what issue
// #16 asks to be at most 0.3; it is taken only where the baseline loses at least
// kLostRatioMinimum, since below that the ratio of two small differences says little.
#pragma once

#include <optional>

#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

inline constexpr double kLostRatioMinimum = 5.0;  // (s) the baseline's least time lost

// The scenario with no objects: none listed, none drawn; everything else as it is.
Scenario without_objects(const Scenario& scenario);

// rmpc_lost / ssm_lost, or nothing when the baseline lost less than kLostRatioMinimum.
std::optional<double> lost_ratio(double rmpc_lost, double ssm_lost);

}  // namespace rmpc::sim
