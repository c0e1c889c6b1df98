// StationWatch: a station is blocked once the phase clock has been held for kHold in a phase bound
// to it with an object named as what holds it (in transit, only while the object's disc covers the
// station), stays blocked naming that object while the clock creeps, and is free again once the
// clock moves on, either way.
#include <catch2/catch.hpp>

#include <optional>

#include "control_fixtures.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/station_watch.h"

namespace {

using rmpc::control::ClockHolder;
using rmpc::control::NominalTrajectory;
using rmpc::control::Phase;
using rmpc::control::StationWatch;

const NominalTrajectory& nominal() {
  static const NominalTrajectory n(rmpc::testing::default_arm(), rmpc::testing::test_task());
  return n;
}

// The middle of the first segment of phase p in the first cycle.
double middle_of(Phase p) {
  for (const auto& seg : nominal().segments())
    if (seg.phase == p) return 0.5 * (seg.start + seg.end);
  FAIL("no segment of that phase");
  return 0.0;
}

// The n-th segment of phase p (0-based, in the trajectory's order).
const NominalTrajectory::Segment& nth(Phase p, int n) {
  for (const auto& seg : nominal().segments())
    if (seg.phase == p && n-- == 0) return seg;
  FAIL("no such segment");
  return nominal().segments().front();
}

// Holds the clock at s from t0 for `seconds` (samples of dt), then returns the watch's report.
std::optional<rmpc::control::Blockage> hold(StationWatch& w, double t0, double seconds, double s,
                                            const ClockHolder& h) {
  const double dt = nominal().dt();
  std::optional<rmpc::control::Blockage> last;
  for (double t = t0; t <= t0 + seconds + 1e-9; t += dt) last = w.update(nominal(), t, s, h);
  return last;
}

ClockHolder at_place(int object = 3, double radius = 0.8) {
  return {object, nominal().task().place.head<2>(), radius};
}

}  // namespace

TEST_CASE("each phase is bound to its station, the return to none") {
  const auto bound = [](double s) { return StationWatch::bound_for(nominal(), s); };
  REQUIRE(bound(middle_of(Phase::kApproach)));
  CHECK(bound(middle_of(Phase::kApproach))->station == Phase::kPick);
  CHECK(bound(middle_of(Phase::kApproach))->transit);
  CHECK(bound(middle_of(Phase::kPick))->station == Phase::kPick);
  CHECK_FALSE(bound(middle_of(Phase::kPick))->transit);
  CHECK(bound(middle_of(Phase::kTransfer))->station == Phase::kPlace);
  CHECK(bound(middle_of(Phase::kTransfer))->transit);
  CHECK(bound(middle_of(Phase::kPlace))->station == Phase::kPlace);
  // Descending goes to the station after it, lifting comes from the one before.
  const auto& descend_to_place = nth(Phase::kDescend, 1);
  const auto& lift_from_pick = nth(Phase::kLift, 0);
  CHECK(bound(0.5 * (descend_to_place.start + descend_to_place.end))->station == Phase::kPlace);
  CHECK(bound(0.5 * (lift_from_pick.start + lift_from_pick.end))->station == Phase::kPick);
  CHECK_FALSE(bound(middle_of(Phase::kReturn)));
}

TEST_CASE("a clock held kHold at the place by an object blocks it, and moving on frees it") {
  StationWatch w;
  const double s = middle_of(Phase::kPlace);
  // Held for less than kHold: not yet.
  CHECK_FALSE(hold(w, 10.0, StationWatch::kHold - 0.2, s, at_place()));
  const auto b = hold(w, 10.9, 0.1, s, at_place());
  REQUIRE(b);
  CHECK(b->object == 3);
  CHECK(b->station == Phase::kPlace);
  CHECK(b->since == Approx(11.0));
  CHECK(b->on_station);
  // It stays so, naming the same object and time, while the clock creeps and whoever holds it.
  const auto still = hold(w, 11.1, 5.0, s + 0.5 * StationWatch::kResume, ClockHolder{});
  REQUIRE(still);
  CHECK(still->object == 3);
  CHECK(still->since == Approx(11.0));
  // The clock moves on: free.
  CHECK_FALSE(w.update(nominal(), 16.2, s + 1.5 * StationWatch::kResume, ClockHolder{}));
  CHECK_FALSE(w.blocked());
  // Set back by a rejoin: free too, and held again it takes kHold once more.
  StationWatch back;
  REQUIRE(hold(back, 0.0, 2.0, s, at_place(1)));
  CHECK_FALSE(back.update(nominal(), 2.1, s - 3.0, at_place(1)));
  CHECK_FALSE(hold(back, 2.2, StationWatch::kHold - 0.3, s - 3.0, at_place(1)));
}

TEST_CASE("a clock held with no object named, or on the way home, blocks nothing") {
  StationWatch none;
  CHECK_FALSE(hold(none, 0.0, 5.0, middle_of(Phase::kPlace), ClockHolder{}));
  StationWatch home;
  CHECK_FALSE(hold(home, 0.0, 5.0, middle_of(Phase::kReturn), at_place()));
  // A clock that moves, even slowly (the baseline's slowed mode), is not held.
  StationWatch slowed;
  const double s0 = middle_of(Phase::kPlace) - 1.0;
  for (int k = 0; k < 100; ++k)
    CHECK_FALSE(slowed.update(nominal(), 0.1 * k, s0 + 0.04 * k, at_place()));
}

TEST_CASE("in transit the station is blocked only while the object's disc covers it") {
  const double s = middle_of(Phase::kTransfer);
  StationWatch on;
  const auto b = hold(on, 0.0, 2.0, s, at_place(2));
  REQUIRE(b);
  CHECK(b->station == Phase::kPlace);
  CHECK(b->object == 2);
  // An object elsewhere on the arc holds the arm back, but the place is free.
  StationWatch off;
  const ClockHolder on_the_arc{2, Eigen::Vector2d(3.5, 0.0), 0.8};
  CHECK_FALSE(hold(off, 0.0, 5.0, s, on_the_arc));
  // At the station itself (descending to it) such an object blocks it, though not standing on it.
  StationWatch descending;
  const auto& descend_to_place = nth(Phase::kDescend, 1);
  const auto near = hold(descending, 0.0, 2.0, descend_to_place.start + 0.5, on_the_arc);
  REQUIRE(near);
  CHECK(near->station == Phase::kPlace);
  CHECK_FALSE(near->on_station);
}
