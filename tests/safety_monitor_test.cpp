// SafetyMonitor: its clearance is a lower bound of the simulator's exact one; it passes a command
// that lets the arm stop clear of every reachable set, or that moves the arm out of one, and
// replaces one that does neither by a stop; a frozen, non-finite or outlying report does not
// shrink a reachable set; an object that walked out of the detection circle is forgotten; and an
// assumed actuator lag lengthens the stop it checks.
#include "rmpc/safety/safety_monitor.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "rmpc/sim/arm_clearance.h"

using rmpc::control::Measurement;
using rmpc::control::ObjectMeasurement;
using rmpc::safety::MonitorSettings;
using rmpc::safety::SafetyMonitor;
using Joints = rmpc::model::Joints<double>;

namespace {

constexpr double kDt = 0.1;
constexpr double kLinkRadius = 0.1;
const rmpc::model::LinkLengths kLinks{2.5, 2.0, 1.0};

MonitorSettings settings(double lag = 0.0) {
  MonitorSettings s;
  s.object_speed = 1.6;
  s.lag = lag;
  s.margin = 0.1;
  s.position_tolerance = 0.1;
  return s;
}

SafetyMonitor monitor(double lag = 0.0) {
  return SafetyMonitor(kLinks, kLinkRadius, kDt, 8.0, settings(lag));
}

// At joints 0 the arm stands up 2.5 m, reaches out 2 m along +x and hangs its last link down to
// z = 1.5 m: its nearest point to an object on the +x axis is at x = 2.
ObjectMeasurement object_at(double x, double vx = 0.0, int id = 0) {
  ObjectMeasurement o;
  o.id = id;
  o.position = Eigen::Vector2d(x, 0.0);
  o.velocity = Eigen::Vector2d(vx, 0.0);
  o.height = 4.0;
  o.radius = 0.3;
  return o;
}

Measurement at(double t, std::initializer_list<ObjectMeasurement> objects) {
  Measurement m;
  m.t = t;
  m.objects = objects;
  return m;
}

// Alpha's rate: negative leans the whole arm out along +x, positive pulls it back.
Joints alpha_rate(double rate) {
  return Joints(rate, 0.0, 0.0, 0.0);
}

}  // namespace

TEST_CASE("the monitor's clearance never exceeds the exact whole-arm clearance") {
  const SafetyMonitor m = monitor();
  const rmpc::sim::ArmClearance exact(kLinks, kLinkRadius);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), coord(-6.0, 6.0), size(0.1, 4.0);
  for (int i = 0; i < 2000; ++i) {
    const Joints q(angle(rng), angle(rng), angle(rng), 2.0 * angle(rng));
    const Eigen::Vector2d c(coord(rng), coord(rng));
    const double r = 0.1 * size(rng), h = size(rng);
    const double bound = m.clearance_bound(q, c, r, h);
    const double truth = exact.clearance(q, c, r, h);
    INFO("pose " << i);
    CHECK(bound <= truth + 1e-9);
    if (truth > 0.0) CHECK(bound >= 0.0 - 1e-9 - truth);  // not pointlessly loose: same sign
  }
  // Beside the arm's last link, horizontally: the bound is exact.
  CHECK(m.clearance_bound(Joints::Zero(), Eigen::Vector2d(3.0, 0.0), 0.3, 4.0) ==
        Approx(3.0 - 2.0 - 0.3 - kLinkRadius));
}

TEST_CASE("a command that lets the arm stop clear passes; one that does not becomes a stop") {
  SECTION("no object, or a command to stand still: nothing to check") {
    SafetyMonitor m = monitor();
    CHECK_FALSE(m.check(at(0.0, {}), alpha_rate(-2.0)).intervened);
    SafetyMonitor n = monitor();
    CHECK_FALSE(n.check(at(0.0, {object_at(2.3)}), Joints::Zero()).intervened);
  }
  SECTION("an object 0.9 m from the arm's reach") {
    // Reachable radius at the sample's end: 0.3 + 0.1 margin + 1.6 m/s x 0.1 s = 0.56 m, so the
    // arm at rest is 2.9 - 2 - 0.56 - 0.1 = 0.24 m clear of it.
    SafetyMonitor slow = monitor();
    const auto v = slow.check(at(0.0, {object_at(2.9)}), alpha_rate(-0.5));  // 0.125 m closer
    CHECK_FALSE(v.intervened);
    CHECK(v.u == alpha_rate(-0.5));
    SafetyMonitor fast = monitor();
    const auto w = fast.check(at(0.0, {object_at(2.9)}), alpha_rate(-2.0));  // 0.5 m closer
    CHECK(w.intervened);
    CHECK(w.object == 0);
    CHECK(w.scale == 0.25);  // 0.125 m closer passes, 0.25 m does not
    CHECK(w.u == 0.25 * alpha_rate(-2.0));
    SafetyMonitor faster = monitor();
    const auto x = faster.check(at(0.0, {object_at(2.9)}), alpha_rate(-8.0));  // 2 m closer
    CHECK(x.intervened);
    CHECK(x.scale == 0.0);  // not even an eighth of it
    CHECK(x.u.isZero());
  }
  SECTION("inside a reachable set already: moving out passes, moving in does not") {
    SafetyMonitor out = monitor();
    CHECK_FALSE(out.check(at(0.0, {object_at(2.5)}), alpha_rate(1.0)).intervened);
    SafetyMonitor in = monitor();
    CHECK(in.check(at(0.0, {object_at(2.5)}), alpha_rate(-0.2)).intervened);
  }
  SECTION("the nearest of several objects decides, and names itself") {
    SafetyMonitor m = monitor();
    const auto v =
        m.check(at(0.0, {object_at(6.0, 0.0, 0), object_at(2.9, 0.0, 3)}), alpha_rate(-2.0));
    CHECK(v.intervened);
    CHECK(v.object == 3);
  }
}

TEST_CASE("reports that would shrink a reachable set unjustly are not believed") {
  const Joints lean = alpha_rate(-0.1);  // 0.025 m closer per sample
  SECTION("a frozen report, repeated while the object is said to move, ages its track") {
    SafetyMonitor fresh = monitor(), frozen = monitor();
    CHECK_FALSE(fresh.check(at(0.0, {object_at(3.5, -0.5)}), lean).intervened);
    CHECK_FALSE(frozen.check(at(0.0, {object_at(3.5, -0.5)}), lean).intervened);
    // One second on: the walker is at 3.0 m. The frozen sensor still says 3.5 m, but the object
    // may be anywhere within 1.6 m/s x 1.1 s of where it was measured.
    CHECK_FALSE(fresh.check(at(1.0, {object_at(3.0, -0.5)}), lean).intervened);
    CHECK(frozen.check(at(1.0, {object_at(3.5, -0.5)}), lean).intervened);
  }
  SECTION("a standing object's identical reports are news") {
    SafetyMonitor m = monitor();
    for (int k = 0; k <= 20; ++k)
      CHECK_FALSE(m.check(at(k * kDt, {object_at(3.5)}), lean).intervened);
  }
  SECTION("a non-finite report leaves the last valid one in place") {
    SafetyMonitor m = monitor();
    CHECK_FALSE(m.check(at(0.0, {object_at(3.5)}), lean).intervened);
    ObjectMeasurement bad = object_at(3.5);
    bad.position.x() = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(m.check(at(0.1, {bad}), lean).intervened);
    // Its track ages: 2 s later its reachable set covers the arm.
    CHECK(m.check(at(2.0, {bad}), lean).intervened);
  }
  SECTION("an outlier is a second hypothesis until the next report settles it") {
    SafetyMonitor m = monitor();
    CHECK_FALSE(m.check(at(0.0, {object_at(3.5)}), lean).intervened);
    CHECK_FALSE(m.check(at(0.1, {object_at(3.5)}), lean).intervened);
    CHECK(m.check(at(0.2, {object_at(2.6)}), lean).intervened);        // 0.9 m in 0.1 s: or is it?
    CHECK_FALSE(m.check(at(0.3, {object_at(3.5)}), lean).intervened);  // it was not
  }
  SECTION("so is a first report that was the outlier") {
    SafetyMonitor m = monitor();
    CHECK(m.check(at(0.0, {object_at(2.6)}), lean).intervened);
    CHECK(m.check(at(0.1, {object_at(3.5)}), lean).intervened);  // which one is it?
    CHECK_FALSE(m.check(at(0.2, {object_at(3.5)}), lean).intervened);
  }
}

TEST_CASE("an unmeasured object is kept until it may have left the detection circle") {
  const Joints lean = alpha_rate(-0.1);
  SafetyMonitor leaving = monitor(), dropped = monitor();
  CHECK_FALSE(leaving.check(at(0.0, {object_at(7.0, 1.0)}), lean).intervened);
  CHECK_FALSE(dropped.check(at(0.0, {object_at(4.5, -1.0)}), lean).intervened);
  // Unmeasured: 1.3 s on, the reachable set about 4.5 m (radius 0.4 + 1.6 x 1.4) covers the arm's
  // reach and stays inside the circle of 8 m, so the object cannot have left: a dropout.
  CHECK(dropped.check(at(1.3, {}), lean).intervened);
  // The one at 7 m could have left within 0.4 s; 3.2 s on, its reachable set would cover the arm.
  CHECK_FALSE(leaving.check(at(3.2, {}), lean).intervened);
}

TEST_CASE("an assumed actuator lag lengthens the stop the monitor checks") {
  // Ideal: the arm stands 0.1 s on, 3.5 - 2 - 0.125 - 0.56 - 0.1 m clear. With a lag of 0.2 s it
  // coasts for about 0.6 s more (until it has under 1 cm to go), while the reachable set grows by
  // about 1 m.
  SafetyMonitor ideal = monitor(0.0), lagging = monitor(0.2);
  CHECK_FALSE(ideal.check(at(0.0, {object_at(3.5)}), alpha_rate(-0.5)).intervened);
  CHECK(lagging.check(at(0.0, {object_at(3.5)}), alpha_rate(-0.5)).intervened);
}

TEST_CASE("settings outside their ranges are refused") {
  MonitorSettings s = settings();
  s.object_speed = -1.0;
  CHECK_THROWS_AS(SafetyMonitor(kLinks, kLinkRadius, kDt, 8.0, s), std::invalid_argument);
  CHECK_THROWS_AS(SafetyMonitor(kLinks, kLinkRadius, 0.0, 8.0, settings()), std::invalid_argument);
}
