#include "object_generator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rmpc/control/arm_footprint.h"
#include "rmpc/sim/random_stream.h"

namespace rmpc::sim {

namespace {

// Drawings of one object before giving up on the station clearance: with a clearance that leaves
// any room, a few suffice; none in this many means the ranges leave none.
constexpr int kMaxDrawings = 10000;

}  // namespace

void draw_objects(const RandomObjects& spec, double detection_radius, int first_id,
                  std::vector<Cylinder>& out) {
  RandomStream rng(spec.seed);
  out.reserve(out.size() + static_cast<std::size_t>(spec.count));
  for (int i = 0; i < spec.count; ++i) {
    for (int drawing = 0;; ++drawing) {
      if (drawing == kMaxDrawings)
        throw std::invalid_argument(fmt::format(
            "no path in the miss_distance range keeps {} m from the pick and the place ({} "
            "drawings of object {} with seed {})",
            spec.station_clearance, kMaxDrawings, i, spec.seed));
      // A fixed number of draws per drawing, in a fixed order: the objects of a seed never change.
      const double phi = rng.uniform(-std::numbers::pi, std::numbers::pi);
      const double miss = rng.uniform(spec.miss_min, spec.miss_max);
      const double side = rng.unit() < 0.5 ? -1.0 : 1.0;
      const double speed = rng.uniform(spec.speed_min, spec.speed_max);
      const double height = rng.uniform(spec.height_min, spec.height_max);
      const double radius = rng.uniform(spec.radius_min, spec.radius_max);
      const double start = rng.uniform(spec.start_min, spec.start_max);

      // Heading: the inward radial direction turned by asin(miss / R), so the closest point of
      // the line to the base is at distance miss; the chord inside the circle is
      // 2 sqrt(R^2 - miss^2).
      const Eigen::Vector2d p0 = detection_radius * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      const double turn = side * std::asin(miss / detection_radius);
      const double heading = phi + std::numbers::pi + turn;
      const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
      const double chord = 2.0 * std::sqrt(detection_radius * detection_radius - miss * miss);
      const bool clear =
          spec.station_clearance <= 0.0 ||
          std::all_of(spec.stations.begin(), spec.stations.end(), [&](auto& s) {
            return control::segment_distance(s, p0, p0 + chord * dir).distance - radius >=
                   spec.station_clearance;
          });
      if (!clear) continue;

      Cylinder c;
      c.id = first_id + i;
      c.p0 = p0;
      c.v = speed * dir;
      c.radius = radius;
      c.height = height;
      c.t_start = start;
      c.t_end = start + chord / speed;
      out.push_back(c);
      break;
    }
  }
}

}  // namespace rmpc::sim
