// MeasurementGuard: each check refuses what it should and lets a clean measurement through as it
// is; an object not measured validly is predicted with a radius grown at max_speed, and a
// prediction no longer sound asks for a protective stop with its cause.
#include "rmpc/control/measurement_guard.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

using rmpc::control::GuardEventKind;
using rmpc::control::GuardSettings;
using rmpc::control::Measurement;
using rmpc::control::MeasurementGuard;
using rmpc::control::ObjectMeasurement;
using rmpc::control::StopCause;

namespace {

constexpr double kDt = 0.1;

GuardSettings settings() {
  GuardSettings g;
  g.max_speed = 2.0;
  g.max_age = 0.5;
  g.predict_limit = 1.0;
  g.position_tolerance = 0.1;
  g.detection_radius = 8.0;
  return g;
}

// Object 0 walking at (-1, 0) m/s from (6, 0), measured at time t with delay `age`.
ObjectMeasurement walker(double t, double age = 0.1) {
  ObjectMeasurement o;
  o.id = 0;
  o.position = Eigen::Vector2d(6.0 - (t - age), 0.0);
  o.velocity = Eigen::Vector2d(-1.0 + 0.01 * t, 0.0);  // errors differ sample to sample
  o.height = 3.0;
  o.radius = 0.3;
  o.age = age;
  return o;
}

Measurement at(double t) {
  Measurement m;
  m.t = t;
  return m;
}

int count(const MeasurementGuard& g, GuardEventKind kind) {
  int n = 0;
  for (const auto& e : g.events()) n += e.kind == kind ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("clean measurements pass as they are") {
  MeasurementGuard guard(settings(), 4);
  for (int k = 0; k < 20; ++k) {
    Measurement m = at(k * kDt);
    m.objects.push_back(walker(m.t));
    const Measurement& out = guard.filter(m);
    REQUIRE(out.objects.size() == 1);
    CHECK(out.objects[0].position == m.objects[0].position);
    CHECK(out.objects[0].radius == 0.3);
    CHECK(guard.events().empty());
    CHECK(guard.stop() == StopCause::kNone);
  }
}

TEST_CASE("a NaN or infinite measurement is refused and the object predicted") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  m.objects.push_back(walker(0.0));
  (void)guard.filter(m);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Measurement n = at(0.1);
    n.objects.push_back(walker(0.1));
    n.objects[0].position.y() = bad;
    MeasurementGuard g = guard;
    const Measurement& out = g.filter(n);
    CHECK(count(g, GuardEventKind::kNonFinite) == 1);
    CHECK(count(g, GuardEventKind::kPredicted) == 1);
    REQUIRE(out.objects.size() == 1);
    // From the last valid one, 0.1 s older, with the radius grown by max_speed * 0.1 s.
    CHECK(out.objects[0].position == m.objects[0].position);
    CHECK(out.objects[0].age == Approx(0.2));
    CHECK(out.objects[0].radius == Approx(0.3 + 2.0 * 0.1));
    CHECK(g.stop() == StopCause::kNone);
  }
}

TEST_CASE("an object with no valid measurement ever makes a protective stop") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  m.objects.push_back(walker(0.0));
  m.objects[0].velocity.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(guard.filter(m).objects.empty());
  CHECK(guard.stop() == StopCause::kNeverValid);
  m = at(0.1);
  m.objects.push_back(walker(0.1));
  CHECK(guard.filter(m).objects.size() == 1);
  CHECK(guard.stop() == StopCause::kNone);
}

TEST_CASE("a measurement older than max_age is refused") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(1.0);
  m.objects.push_back(walker(1.0, 0.6));
  CHECK(guard.filter(m).objects.empty());
  CHECK(count(guard, GuardEventKind::kTooOld) == 1);
}

TEST_CASE("a jump faster than max_speed is refused, one within it is not") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  m.objects.push_back(walker(0.0));
  (void)guard.filter(m);
  Measurement far = at(0.1);
  far.objects.push_back(walker(0.1));
  far.objects[0].position.y() += 2.0 * 0.1 + 0.1 + 0.5;  // beyond max_speed dt + tolerance
  MeasurementGuard g = guard;
  (void)g.filter(far);
  CHECK(count(g, GuardEventKind::kImpossibleJump) == 1);
  CHECK(count(g, GuardEventKind::kPredicted) == 1);
  Measurement near = at(0.1);
  near.objects.push_back(walker(0.1));
  near.objects[0].position.y() += 0.1;  // 0.1 m sideways as it walks 0.1 m: 0.14 m < 0.3 m
  CHECK(guard.filter(near).objects[0].position == near.objects[0].position);
  CHECK(guard.events().empty());
}

TEST_CASE("a repeated report (a frozen sensor) is refused as stale") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  m.objects.push_back(walker(0.0));
  (void)guard.filter(m);
  m.t = 0.1;
  (void)guard.filter(m);
  CHECK(count(guard, GuardEventKind::kStale) == 1);
  CHECK(count(guard, GuardEventKind::kPredicted) == 1);
}

TEST_CASE("an object unmeasured beyond predict_limit stops the arm, until measured again") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  m.objects.push_back(walker(0.0));
  (void)guard.filter(m);
  int k = 1;
  for (; k * kDt <= 1.0 + 1e-9; ++k) {
    CHECK(guard.filter(at(k * kDt)).objects.size() == 1);
    CHECK(guard.stop() == StopCause::kNone);
  }
  const Measurement& lost = guard.filter(at(k * kDt));
  CHECK(guard.stop() == StopCause::kObjectLost);
  REQUIRE(lost.objects.size() == 1);
  CHECK(lost.objects[0].radius == Approx(0.3 + 2.0 * k * kDt));
  // Measured again far from where it was last: after a loss there is no jump check.
  Measurement back = at((k + 1) * kDt);
  back.objects.push_back(walker(back.t));
  back.objects[0].position.y() += 3.0;
  CHECK(guard.filter(back).objects.size() == 1);
  CHECK(guard.stop() == StopCause::kNone);
  CHECK(guard.events().empty());
}

TEST_CASE("an object predicted out of the detection circle is forgotten") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  ObjectMeasurement o = walker(0.0);
  o.position = Eigen::Vector2d(7.5, 0.0);
  o.velocity = Eigen::Vector2d(2.0, 0.0);  // walking out
  m.objects.push_back(o);
  (void)guard.filter(m);
  // Predicted to 7.5 + 2 * 0.2 = 7.9 m at 0.1 s, inside; to 8.1 m at 0.2 s, gone.
  CHECK(guard.filter(at(0.1)).objects.size() == 1);
  CHECK(guard.filter(at(0.2)).objects.empty());
  CHECK(guard.events().empty());
  for (int k = 3; k < 30; ++k) CHECK(guard.filter(at(k * kDt)).objects.empty());
  CHECK(guard.stop() == StopCause::kNone);
}

TEST_CASE("an object unreported at the circle's edge has left: forgotten, not predicted") {
  MeasurementGuard guard(settings(), 4);
  Measurement m = at(0.0);
  ObjectMeasurement o = walker(0.0);
  o.position = Eigen::Vector2d(7.7, 0.0);   // 7.7 + 2 * (0.1 + 0.1) = 8.1: it may be out
  o.velocity = Eigen::Vector2d(-0.3, 0.0);  // an error that points it back in
  m.objects.push_back(o);
  (void)guard.filter(m);
  CHECK(guard.filter(at(0.1)).objects.empty());
  CHECK(guard.events().empty());
  // Reported but invalid there, it is known to be inside: predicted.
  MeasurementGuard again(settings(), 4);
  (void)again.filter(m);
  Measurement bad = at(0.1);
  bad.objects.push_back(walker(0.1));
  bad.objects[0].position.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(again.filter(bad).objects.size() == 1);
  CHECK(count(again, GuardEventKind::kPredicted) == 1);
}

TEST_CASE("guard settings out of range are refused") {
  GuardSettings g = settings();
  g.max_speed = 0.0;
  CHECK_THROWS_AS(MeasurementGuard(g, 1), std::invalid_argument);
  g = settings();
  g.position_tolerance = -1.0;
  CHECK_THROWS_AS(MeasurementGuard(g, 1), std::invalid_argument);
}
