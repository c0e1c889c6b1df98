// PlausibleRange: the values a physical quantity read from a file or a command line may take,
// wider than any real arm, cell or person needs and narrow enough that a typo (1e300, 5e-324)
// or a corrupted file is refused with the range in the message instead of being simulated.
// The limits below are the one place these ranges are written; the README's "Bad input" section
// quotes them.
#pragma once

#include <cmath>
#include <cstddef>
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
// An object's acceleration bound on the floor (a walker's is a few m/s^2).
inline constexpr PlausibleRange kObjectAcceleration{0.0, 50.0, true, "m/s^2"};
// A rate of return, e.g. a stochastic walker's pull toward its mean velocity.
inline constexpr PlausibleRange kReversionRate{0.0, 100.0, false, "1/s"};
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

// rmpc validate's continuous actuator models: the lag's time constant, the second-order rate
// loop's natural frequency, damping ratio and acceleration limit.
inline constexpr PlausibleRange kActuatorTimeConstant{1e-3, 10.0, false, "s"};
// An actuator lag the safety monitor assumes: 0 for an arm that follows its command at once.
inline constexpr PlausibleRange kActuatorLag{0.0, 10.0, false, "s"};
inline constexpr PlausibleRange kNaturalFrequency{0.1, 1e3, false, "rad/s"};
inline constexpr PlausibleRange kDampingRatio{0.01, 10.0, false, ""};
// The same range bounds a joint's acceleration in an arm file (its acceleration_bounds).
inline constexpr PlausibleRange kAcceleration{0.01, 1e4, false, "rad/s^2"};
// Injected faults: a factor on the sensor's error bounds (beyond 1: beyond what the controllers
// assume), and the noise on measured joint angles.
inline constexpr PlausibleRange kErrorFactor{0.0, 100.0, false, ""};
inline constexpr PlausibleRange kJointNoise{0.0, 1.0, false, "rad"};
// Objects moving this many times faster than the scenario says (1: as it says).
inline constexpr PlausibleRange kSpeedFactor{1.0, 10.0, false, ""};
// The RMPC's solve budgets: Ipopt iterations, and wall-clock time per solve.
inline constexpr int kMaxSolveIterations = 100000;
inline constexpr PlausibleRange kSolveBudgetMs{0.0, 60000.0, true, "ms"};
// CVODE's tolerances: tighter than the rounding of doubles allows, or looser than a tenth, they
// give no truth to compare with.
inline constexpr PlausibleRange kRelativeTolerance{1e-12, 0.1, false, ""};
inline constexpr PlausibleRange kAbsoluteTolerance{1e-15, 1.0, false, ""};
// rmpc validate's dense points per sample, and in one run (samples times points per sample),
// all of which it keeps in memory.
inline constexpr int kMaxDensePoints = 10000;
inline constexpr std::int64_t kMaxDensePointsPerRun = 5'000'000;

inline constexpr int kMaxHorizon = 1000;      // prediction horizon N
inline constexpr int kMaxObjects = 10000;     // objects in one scenario
inline constexpr int kMaxWaypoints = 1000;    // waypoints of one object's path
inline constexpr int kMaxGroupMembers = 100;  // objects of one group
// Segments of all the objects' paths of one scenario (a walker has one per step).
inline constexpr std::int64_t kMaxPathSegments = 4'000'000;
inline constexpr int kMaxCycles = 10000;           // pick-and-place cycles in one task
inline constexpr int kMaxSubsteps = 1000;          // clearance checks per control sample
inline constexpr std::int64_t kMaxBatch = 100000;  // scenarios in one batch
// Simulated samples times clearance sub-steps in one run: bounds the work before it starts.
inline constexpr std::int64_t kMaxSubstepsPerRun = 100'000'000;
// Control samples in one run (a day at a sample time of 0.1 s is 864,000), and the longest
// nominal trajectory of a task (a longer one could not be done in any run). One CSV row each.
inline constexpr std::int64_t kMaxSamplesPerRun = 1'000'000;
// Samples times objects in one run: the object states a run records and writes (four CSV
// columns each), kept so that a run's file stays within kMaxRunBytes.
inline constexpr std::int64_t kMaxObjectStatesPerRun = 4'000'000;
// An arm's name: it becomes the C prefix of its solver package and of the symbols in it.
inline constexpr std::size_t kMaxNameLength = 64;

// Input sizes: a configuration file is kilobytes; a run file of a day at 1 ms with many objects
// is a few hundred megabytes.
inline constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;  // 1 MiB
inline constexpr std::uintmax_t kMaxRunBytes = 512u << 20;   // 512 MiB

}  // namespace limits
}  // namespace rmpc::config
