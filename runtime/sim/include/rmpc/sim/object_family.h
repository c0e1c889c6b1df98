// ObjectFamily: a rule for drawing the objects of a run from a seed, richer than a scenario's
// [random] section (rmpc campaign's families, examples/campaigns/). Each kind draws `count`
// objects (an integer in [count_min, count_max]) with radius, height and (moving kinds) speed
// uniform in their ranges:
//  - kCrossing: starts on the detection circle at a time in `start`, walks a straight line
//    passing the base at a distance in `miss` ([random]'s rule, station_clearance included),
//    or moves about that line as `motion` says (DrawnMotion, [random.motion]'s models);
//  - kCrowd: one such line for the whole group, its members spread uniformly over a disk of
//    radius `spread` about the line's start and walking together;
//  - kTall: a crossing whose height is `height` above the tallest object the RMPC can fly over
//    (tall_threshold), so it must retract or stop instead (with `motion` too);
//  - kStanding: stands still from a time in `start` for a time in `duration`, its edge at a
//    distance in `distance` from the pick, the place or the transfer path (`near`, one drawn);
//  - kLate: appears inside the detection circle, at a radius in `appear_radius`, and walks a
//    line passing the base at a distance in `miss` (below appear_radius);
//  - kPhased: a crossing timed so that it passes closest to the base `offset` seconds after the
//    start of a task phase (`phase`, in a cycle drawn among the task's).
// The draws are a pure function of the family, the scenario (its arm, task and detection
// circle) and the seed.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "rmpc/control/phase.h"
#include "rmpc/model/interval.h"
#include "rmpc/sim/cylinder.h"
#include "rmpc/sim/drawn_motion.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

enum class FamilyKind { kCrossing, kCrowd, kTall, kStanding, kLate, kPhased };

// Where a standing object is placed.
enum class StandingNear { kPick, kPlace, kPath };

struct ObjectFamily {
  FamilyKind kind = FamilyKind::kCrossing;
  int count_min = 1, count_max = 1;
  model::Interval start{0.0, 0.0};                   // (s)
  model::Interval radius{0.3, 0.3};                  // (m)
  model::Interval height{2.0, 4.5};                  // (m); for kTall, above tall_threshold
  model::Interval speed{0.5, 1.5};                   // (m/s)
  model::Interval miss{2.5, 4.5};                    // (m) the path's least distance from the base
  double station_clearance = 0.0;                    // kCrossing (RandomObjects::station_clearance)
  std::optional<DrawnMotion> motion;                 // kCrossing, kTall; none: straight lines
  double spread = 1.0;                               // kCrowd (m)
  std::vector<StandingNear> near;                    // kStanding
  model::Interval distance{0.5, 1.0};                // kStanding: edge from the point (m)
  model::Interval duration{10.0, 30.0};              // kStanding (s)
  model::Interval appear_radius{4.0, 6.0};           // kLate (m)
  control::Phase phase = control::Phase::kTransfer;  // kPhased
  model::Interval offset{0.0, 0.0};                  // kPhased (s)
};

// The tallest object (m) the RMPC flies over rather than retracting from, for this arm: its
// lift limit less the RmpcController's reserve and height margin and the arm's delta_z.
double tall_threshold(const config::ArmConfig& arm);

// The objects of one run, with ids 0, 1, ...; std::invalid_argument when the family's ranges
// leave no valid drawing (e.g. no crossing path keeps its station clearance).
std::vector<Cylinder> draw_family(const ObjectFamily& family, const Scenario& scenario,
                                  std::uint64_t seed);

}  // namespace rmpc::sim
