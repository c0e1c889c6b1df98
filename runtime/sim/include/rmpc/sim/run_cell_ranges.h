// The values a run file's cells may hold beyond the config::limits they are made of: what the
// simulator can write for a run within those limits, so that anything else is a corrupted file.
#pragma once

#include <cstdint>

#include "rmpc/config/plausible_range.h"

namespace rmpc::sim {

// A solve time: up to the longest run.
inline constexpr config::PlausibleRange kSolveMs{0.0, 1000.0 * config::limits::kDuration.upper,
                                                 false, "ms"};
// An object's position: it may walk on from the cell at the highest speed for the longest run.
inline constexpr double kObjectReach =
    config::limits::kCoordinate.upper +
    config::limits::kVelocity.upper * config::limits::kDuration.upper;
inline constexpr config::PlausibleRange kObjectCoordinate{-kObjectReach, kObjectReach, false, "m"};
// A clearance: an overlap of at most a link's radius and an object's, or a distance up to the
// farthest object (+inf, where none is present, is allowed by the reader).
inline constexpr config::PlausibleRange kClearance{-2.0 * config::limits::kLength.upper,
                                                   2.0 * kObjectReach, false, "m"};
// Samples in one run: the most the simulator runs.
inline constexpr std::int64_t kMaxRunSamples = config::limits::kMaxSamplesPerRun;

}  // namespace rmpc::sim
