// PlausibleRange: the values a physical quantity read from a file or a command line may take,
// wider than any real arm, cell or person needs and narrow enough that a typo (1e300, 5e-324)
// or a corrupted file is refused with the range in the message instead of being simulated.
// The limits below are the one place these ranges are written; the README's "Bad input" section
// quotes them.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>

namespace rmpc::config {

struct PlausibleRange {
  double lower = 0.0;
  double upper = 0.0;
  bool lower_open = false;  // (lower, upper] rather than [lower, upper]
  std::string_view unit;    // printed after the range, e.g. "m"; may be empty

  bool contains(double v) const {
    return std::isfinite(v) && (lower_open ? v > lower : v >= lower) && v <= upper;
  }
  // "(0, 100] m"
  std::string describe() const;
};

namespace limits {

// Lengths of the arm (links, reach), object radii and heights, clearances, margins.
inline constexpr PlausibleRange kLength{0.0, 100.0, true, "m"};
// The same where 0 is meaningful (a margin, a clearance, a floor offset).
inline constexpr PlausibleRange kNonNegativeLength{0.0, 100.0, false, "m"};
// A coordinate in the cell (task points, object positions, heights of floor and ceiling).
inline constexpr PlausibleRange kCoordinate{-1000.0, 1000.0, false, "m"};
// Joint angles: two turns either way.
inline constexpr PlausibleRange kAngle{-4.0 * std::numbers::pi, 4.0 * std::numbers::pi, false,
                                       "rad"};
// Joint rates.
inline constexpr PlausibleRange kRate{-100.0, 100.0, false, "rad/s"};
// Object speeds and velocity components, velocity error bounds.
inline constexpr PlausibleRange kSpeed{0.0, 20.0, false, "m/s"};
inline constexpr PlausibleRange kVelocity{-20.0, 20.0, false, "m/s"};
// The controller's sample time.
inline constexpr PlausibleRange kSampleTime{1e-3, 1.0, false, "s"};
// Times within a run (object start and end, delays, dwell, the run's length): up to one day.
inline constexpr PlausibleRange kDuration{0.0, 86400.0, false, "s"};
// A time relative to another one (e.g. an object's arrival against the start of a task phase).
inline constexpr PlausibleRange kTimeOffset{-86400.0, 86400.0, false, "s"};
// Cost weights, the slack bound and gains: dimensionless.
inline constexpr PlausibleRange kWeight{0.0, 1e6, false, ""};
// A dimensionless factor in [0, 1].
inline constexpr PlausibleRange kFraction{0.0, 1.0, false, ""};

inline constexpr int kMaxHorizon = 1000;       // prediction horizon N
inline constexpr int kMaxObjects = 10000;      // objects in one scenario
inline constexpr int kMaxCycles = 10000;       // pick-and-place cycles in one task
inline constexpr int kMaxSubsteps = 1000;      // clearance checks per control sample
inline constexpr std::int64_t kMaxBatch = 100000;  // scenarios in one batch
// Simulated samples times clearance sub-steps in one run: bounds the work before it starts.
inline constexpr std::int64_t kMaxSubstepsPerRun = 100'000'000;

// Input sizes: a configuration file is kilobytes; a run file of a day at 1 ms with many objects
// is a few hundred megabytes.
inline constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;    // 1 MiB
inline constexpr std::uintmax_t kMaxRunBytes = 512u << 20;     // 512 MiB

}  // namespace limits
}  // namespace rmpc::config
