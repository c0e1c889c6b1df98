#include "rmpc/sim/sensor_model.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using rmpc::control::Measurement;
using rmpc::sim::Cylinder;
using rmpc::sim::SensorModel;
using rmpc::sim::SensorSettings;

namespace {

std::vector<Cylinder> objects() {
  std::vector<Cylinder> c(4);
  for (int i = 0; i < 4; ++i) {
    Cylinder& o = c[static_cast<std::size_t>(i)];
    o.id = i;
    o.p0 = Eigen::Vector2d(6.0 - i, -3.0 + 1.5 * i);
    o.v = Eigen::Vector2d(-0.4, 0.3 * (i - 1.5));
    o.radius = 0.2 + 0.05 * i;
    o.height = 2.0 + 0.5 * i;
  }
  c[3].t_start = 5.0;  // appears later
  return c;
}

SensorSettings settings(std::uint64_t seed, double scale = 1.0) {
  SensorSettings s;
  s.seed = seed;
  s.delay_min = 0.05;
  s.delay_max = 0.2;
  s.error_scale = scale;
  return s;
}

const rmpc::model::DisturbanceSet kBounds{0.3, 0.1};

}  // namespace

TEST_CASE("the sensor's errors stay within their bounds and delays within their range") {
  const auto truth = objects();
  SensorModel sensor(settings(7, 0.8), kBounds, 8.0, truth.size());
  CHECK(sensor.velocity_error_bound() == Approx(0.24));
  CHECK(sensor.height_error_bound() == Approx(0.08));
  Measurement m;
  double max_wv = 0.0, max_wz = 0.0, min_delay = 1.0, max_delay = 0.0;
  int seen = 0;
  const rmpc::model::Joints<double> x(0.1, 0.2, 0.3, 0.4);
  for (int k = 0; k < 4000; ++k) {
    const double t = 0.1 * k * 0.005;  // 0 .. 2 s, densely
    sensor.measure(t, x, truth, m);
    CHECK(m.t == t);
    CHECK(m.x == x);
    CHECK(sensor.last_delay() >= 0.05);
    CHECK(sensor.last_delay() <= 0.2);
    min_delay = std::min(min_delay, sensor.last_delay());
    max_delay = std::max(max_delay, sensor.last_delay());
    for (const auto& o : m.objects) {
      const Cylinder& c = truth[static_cast<std::size_t>(o.id)];
      ++seen;
      const double wv = (o.velocity - c.v).norm(), wz = std::abs(o.height - c.height);
      REQUIRE(wv <= 0.24 + 1e-12);
      REQUIRE(wz <= 0.08 + 1e-12);
      max_wv = std::max(max_wv, wv);
      max_wz = std::max(max_wz, wz);
      CHECK(o.radius == c.radius);
      CHECK(o.age <= sensor.last_delay() + 1e-12);
      // The position of the moment measured, exactly.
      CHECK((o.position - c.position(t - o.age)).norm() < 1e-12);
    }
  }
  CHECK(seen > 0);
  // The errors and delays fill their ranges (they are not all zero or all the same).
  CHECK(max_wv > 0.22);
  CHECK(max_wz > 0.075);
  CHECK(min_delay < 0.06);
  CHECK(max_delay > 0.19);
}

TEST_CASE("only objects present inside the detection circle are measured") {
  auto truth = objects();
  truth[0].p0 = Eigen::Vector2d(9.0, 0.0);  // outside an 8 m circle
  truth[0].v = Eigen::Vector2d(-1.0, 0.0);  // and inside after 1 s
  truth[1].t_end = 0.5;                     // gone at 0.5 s
  SensorModel sensor(settings(3), kBounds, 8.0, truth.size());
  Measurement m;
  auto ids = [&m] {
    std::vector<int> v;
    for (const auto& o : m.objects) v.push_back(o.id);
    return v;
  };
  sensor.measure(0.0, rmpc::model::Joints<double>::Zero(), truth, m);
  CHECK(ids() == std::vector<int>{1, 2});
  sensor.measure(2.0, rmpc::model::Joints<double>::Zero(), truth, m);
  CHECK(ids() == std::vector<int>{0, 2});
  // Just after it appeared, an object is reported as first seen, younger than the delay.
  sensor.measure(5.01, rmpc::model::Joints<double>::Zero(), truth, m);
  CHECK(ids() == std::vector<int>{0, 2, 3});
  CHECK(m.objects[2].age == Approx(0.01));
  CHECK((m.objects[2].position - truth[3].p0).norm() < 1e-12);
}

TEST_CASE("the sensor is deterministic for a seed, and does not allocate once sized") {
  const auto truth = objects();
  SensorModel a(settings(11), kBounds, 8.0, truth.size());
  SensorModel b(settings(11), kBounds, 8.0, truth.size());
  SensorModel c(settings(12), kBounds, 8.0, truth.size());
  Measurement ma, mb, mc;
  const auto* data = ma.objects.data();
  CHECK(ma.objects.capacity() == 0);
  bool differs = false;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.1 * k;
    a.measure(t, rmpc::model::Joints<double>::Zero(), truth, ma);
    b.measure(t, rmpc::model::Joints<double>::Zero(), truth, mb);
    c.measure(t, rmpc::model::Joints<double>::Zero(), truth, mc);
    if (k == 0) data = ma.objects.data();  // sized at the first measurement, then kept
    CHECK(ma.objects.data() == data);
    CHECK(ma.objects.capacity() == truth.size());
    REQUIRE(ma.objects.size() == mb.objects.size());
    for (std::size_t i = 0; i < ma.objects.size(); ++i) {
      CHECK(ma.objects[i].velocity == mb.objects[i].velocity);
      CHECK(ma.objects[i].height == mb.objects[i].height);
      CHECK(ma.objects[i].age == mb.objects[i].age);
    }
    if (!mc.objects.empty() && !ma.objects.empty())
      differs = differs || mc.objects[0].velocity != ma.objects[0].velocity;
  }
  CHECK(differs);
}

TEST_CASE("error_scale 0 and a fixed delay give the truth, delayed") {
  const auto truth = objects();
  SensorSettings s = settings(5, 0.0);
  s.delay_min = s.delay_max = 0.1;
  SensorModel sensor(s, kBounds, 8.0, truth.size());
  Measurement m;
  sensor.measure(3.0, rmpc::model::Joints<double>::Zero(), truth, m);
  REQUIRE(!m.objects.empty());
  for (const auto& o : m.objects) {
    const Cylinder& c = truth[static_cast<std::size_t>(o.id)];
    CHECK(o.velocity == c.v);
    CHECK(o.height == c.height);
    CHECK(o.age == Approx(0.1));
    CHECK((o.position - c.position(2.9)).norm() < 1e-12);
  }
}
