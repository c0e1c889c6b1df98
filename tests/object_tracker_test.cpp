// ObjectTracker against hand-computed cases: a standing object's velocity bound shrinks to
// a_max T / 2 (T the shortest span between frames), a steady walker's velocity is its own once
// two frames are in, a turn beyond a_max starts the track over, a late frame leaves it as it is,
// an object that reappears starts over; untracked, each object is its measurement with delta_v;
// and update() allocates nothing once warm.
#include "rmpc/control/object_tracker.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "rmpc/control/measurement.h"

// Every allocation of the program is counted, for the check that update() makes none. All the
// unaligned forms are replaced, so that each allocation is freed by its own kind (ASan checks).
namespace {
std::atomic<long> g_allocations{0};
void* counted_alloc(std::size_t n) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace
void* operator new(std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted_alloc(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace {

using Eigen::Vector2d;
using rmpc::control::Measurement;
using rmpc::control::ObjectMeasurement;
using rmpc::control::ObjectTracker;

constexpr double kDeltaV = 0.3;  // the sensor's velocity error bound (m/s)
constexpr double kDt = 0.1;      // the sample time (s)
constexpr std::size_t kIds = 4;

// One object measured at time t, its frame `age` old: at `position` then, velocity measured as
// `velocity`, its acceleration bound a_max.
Measurement frame(double t, const Vector2d& position, const Vector2d& velocity, double age,
                  double a_max, int id = 0) {
  Measurement m;
  m.t = t;
  ObjectMeasurement o;
  o.id = id;
  o.position = position;
  o.velocity = velocity;
  o.height = 1.8;
  o.radius = 0.3;
  o.age = age;
  o.acceleration = a_max;
  m.objects.push_back(o);
  return m;
}

// The velocity error of the sample k: around the disc of radius delta_v, `scale` of the way out.
Vector2d sensor_error(int k, double scale = 1.0) {
  const double angle = 2.4 * k;
  return scale * kDeltaV * Vector2d(std::cos(angle), std::sin(angle));
}

// The estimate holds the truth: the velocity within its bound, the position the one measured.
void require_holds(const ObjectMeasurement& e, Vector2d v_true) {
  INFO("velocity " << e.velocity.transpose() << " +- " << e.velocity_bound << ", true "
                   << v_true.transpose());
  REQUIRE((e.velocity - v_true).norm() <= e.velocity_bound + 1e-9);
}

}  // namespace

TEST_CASE("a standing object: the velocity bound shrinks from delta_v to a_max T / 2") {
  const double a_max = 0.5;
  ObjectTracker tracker(kDeltaV, kDt, kIds);
  const Vector2d p(2.0, 1.0);
  double bound = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double t = k * kDt;
    // Errors a third of delta_v: the measured discs hold the positions' disc about zero.
    const ObjectMeasurement& e =
        tracker.update(frame(t, p, sensor_error(k, 1.0 / 3.0), 0.1, a_max)).objects.front();
    require_holds(e, Vector2d::Zero());
    CHECK(tracker.restarted(0) == (k == 0));
    if (k == 0) CHECK(e.velocity_bound == kDeltaV);
    CHECK(e.position == p);
    CHECK(e.age == Approx(0.1));
    bound = e.velocity_bound;
  }
  // The shortest span is a sample, 0.1 s: |v - 0| <= a_max * 0.1 / 2 = 0.025 m/s.
  CHECK(bound == Approx(a_max * kDt / 2.0).margin(1e-8));

  // With a_max = 0 (straight lines) the frames pin the velocity to zero, up to rounding.
  ObjectTracker still(kDeltaV, kDt, kIds);
  for (int k = 0; k < 3; ++k)
    bound =
        still.update(frame(k * kDt, p, sensor_error(k), 0.1, 0.0)).objects.front().velocity_bound;
  CHECK(bound < 1e-8);
}

TEST_CASE("a steady walker: its velocity is known from two frames, the delay compensated") {
  ObjectTracker tracker(kDeltaV, kDt, kIds);
  const Vector2d p0(6.0, -2.0), v(-0.8, 0.6);
  // Delays drawn in [0.05, 0.15] s: the frames' stamps are not a sample apart.
  const double ages[] = {0.05, 0.12, 0.08, 0.15, 0.05, 0.1};
  for (int k = 0; k < 6; ++k) {
    const double t = k * kDt, stamp = t - ages[k];
    const ObjectMeasurement& e =
        tracker.update(frame(t, p0 + v * stamp, v + sensor_error(k), ages[k], 0.0)).objects.front();
    require_holds(e, v);
    if (k == 0) {
      CHECK(e.velocity_bound == kDeltaV);
      CHECK(e.velocity == v + sensor_error(0));
    } else {
      CHECK(e.velocity_bound < 1e-7);
      CHECK((e.velocity - v).norm() < 1e-7);
      // The track's position is the latest frame's, `age` old: predicting from it is exact.
      CHECK((e.position + e.velocity * e.age - (p0 + v * t)).norm() < 1e-7);
    }
  }
}

TEST_CASE("a turn beyond a_max starts the track over from the measurement") {
  const double a_max = 0.5;
  ObjectTracker tracker(kDeltaV, kDt, kIds);
  // Walking +x at 1 m/s, then +y from t = 1 s on: a change of 1.41 m/s at once.
  const auto truth = [](double s) { return s <= 1.0 ? Vector2d(s, 0.0) : Vector2d(1.0, s - 1.0); };
  const auto velocity = [](double s) { return s <= 1.0 ? Vector2d(1, 0) : Vector2d(0, 1); };
  double bound_before = 0.0;
  for (int k = 0; k <= 11; ++k) {
    const double t = k * kDt + 0.1, stamp = t - 0.1;
    const ObjectMeasurement& e =
        tracker.update(frame(t, truth(stamp), velocity(stamp), 0.1, a_max)).objects.front();
    require_holds(e, velocity(stamp));
    if (k == 10) bound_before = e.velocity_bound;  // the stamp at the corner, still on +x
    if (k == 11) {
      // The frame after the corner: no velocity within the previous estimate grown by
      // a_max * 0.1 is within delta_v of (0, 1) m/s.
      CHECK(tracker.restarted(0));
      CHECK(e.velocity_bound == kDeltaV);
      CHECK(e.velocity == Vector2d(0, 1));
    } else {
      CHECK(tracker.restarted(0) == (k == 0));
    }
  }
  CHECK(bound_before == Approx(a_max * kDt / 2.0).margin(1e-8));
}

TEST_CASE("a late frame leaves the track as it is; a reappearing object starts over") {
  const double a_max = 0.5;
  ObjectTracker tracker(kDeltaV, kDt, kIds);
  const Vector2d p0(3.0, 3.0), v(0.0, -0.5);
  ObjectMeasurement last;
  for (int k = 0; k < 10; ++k) {
    const double t = k * kDt, stamp = t - 0.1;
    last =
        tracker.update(frame(t, p0 + v * stamp, v + sensor_error(k), 0.1, a_max)).objects.front();
  }
  // At t = 1.0 the frame is 0.35 s old, older than the track's latest (0.8 s).
  const double t = 1.0, stamp = t - 0.35;
  const ObjectMeasurement& late =
      tracker.update(frame(t, p0 + v * stamp, v + sensor_error(10), 0.35, a_max)).objects.front();
  CHECK_FALSE(tracker.restarted(0));
  CHECK(late.position == last.position);
  CHECK(late.velocity == last.velocity);
  CHECK(late.velocity_bound == last.velocity_bound);
  CHECK(late.age == Approx(0.2));  // from the latest stamp, 0.8 s

  // Not reported at 1.1 and 1.2 s: at 1.3 s it is back, and its track starts over.
  const double back = 1.3;
  const ObjectMeasurement& again =
      tracker.update(frame(back, p0 + v * (back - 0.1), v + sensor_error(13), 0.1, a_max))
          .objects.front();
  CHECK(tracker.restarted(0));
  CHECK(again.velocity_bound == kDeltaV);
  CHECK(again.velocity == v + sensor_error(13));
}

TEST_CASE("untracked, each object is its latest measurement with delta_v") {
  ObjectTracker tracker(kDeltaV, kDt, kIds, false);
  CHECK_FALSE(tracker.tracked());
  for (int k = 0; k < 5; ++k) {
    const Measurement m = frame(k * kDt, Vector2d(1.0, 2.0), sensor_error(k), 0.07, 0.5, 2);
    const ObjectMeasurement& e = tracker.update(m).objects.front();
    CHECK(e.id == 2);
    CHECK(e.position == m.objects.front().position);
    CHECK(e.velocity == m.objects.front().velocity);
    CHECK(e.age == m.objects.front().age);
    CHECK(e.velocity_bound == kDeltaV);
  }
}

TEST_CASE("the tracker refuses a negative velocity error or a sample time that is not positive") {
  CHECK_THROWS_AS(ObjectTracker(-0.1, kDt, kIds), std::invalid_argument);
  CHECK_THROWS_AS(ObjectTracker(kDeltaV, 0.0, kIds), std::invalid_argument);
  CHECK_THROWS_AS(ObjectTracker(kDeltaV, std::nan(""), kIds), std::invalid_argument);
}

TEST_CASE("update() allocates nothing once it holds room for the ids") {
  ObjectTracker tracker(kDeltaV, kDt, kIds);
  Measurement m = frame(0.0, Vector2d(4.0, 0.0), Vector2d(-0.5, 0.0), 0.1, 0.5);
  m.objects.push_back(m.objects.front());
  m.objects.back().id = 3;
  double sum = 0.0;
  const long before = g_allocations.load();
  for (int k = 0; k < 100; ++k) {
    m.t = k * kDt;
    for (ObjectMeasurement& o : m.objects) o.position = Vector2d(4.0 - 0.5 * (m.t - 0.1), o.id);
    for (const ObjectMeasurement& e : tracker.update(m).objects) sum += e.velocity_bound;
  }
  CHECK(g_allocations.load() == before);
  CHECK(std::isfinite(sum));
}
