// ObjectTracker: a set-membership estimate of each object's velocity from its history of delayed
// measurements, so that the controllers' predictions are as wide as what has been observed
// allows: small for an object standing still or walking steadily, the sensor's delta_v just
// after an object appears or turns.
//
// It rests on what the sensor guarantees (the paper's W, eq. 20, as sim::SensorModel draws it):
// a measured position is exact at its time stamp t - age, the age is exact, the measured velocity
// is within delta_v of the truth; and on the object's acceleration being at most a_max, as its
// measurement declares (ObjectMeasurement::acceleration: 0 for a straight walker). Then the
// velocity v at the latest stamp lies in
//  - the measured velocity's disc, radius delta_v;
//  - for each earlier position p_j of the window, T seconds before the latest p, the disc about
//    the mean velocity (p - p_j) / T of radius a_max T / 2 (+ 2 kPositionTolerance / T);
//  - the previous estimate's disc, its radius grown by a_max times the time between the stamps.
// Their intersection is bounded by a disc (velocity, velocity_bound), which the estimate reports
// with the latest position and its age: the object's axis tau seconds after the stamp is within
// velocity_bound tau + a_max tau^2 / 2 of position + velocity tau. For a straight walker two
// frames pin its velocity; a standing object with a_max > 0 keeps a_max T / 2, T the shortest
// span between its frames.
//
// An empty intersection means the history breaks the assumptions (a turn beyond a_max, a fault):
// the track starts over from the latest measurement, as it does for a new object and for one not
// reported at the sample before. A frame not newer than the track's latest (a late one, or a
// guard's prediction of a lost object) leaves the estimate as it is, its age growing. Under
// faults that break the sensor's guarantees (position noise, outliers, errors beyond delta_v) the
// estimate may not hold the truth; the simulator counts such prediction misses.
//
// Untracked (tracked = false), each object is its latest measurement with velocity_bound =
// delta_v: the paper's prediction. update() does not allocate once the tracker holds room for the
// ids seen (`capacity` of them are reserved).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "rmpc/control/measurement.h"

namespace rmpc::control {

class ObjectTracker {
 public:
  // Earlier positions kept per object for the velocity bound.
  static constexpr std::size_t kWindow = 8;
  // Positions are exact up to this (m): rounding, not a sensor error.
  static constexpr double kPositionTolerance = 1e-10;

  // velocity_error: delta_v (m/s); sample_time: the controller's dt (s), to tell an object
  // reported at consecutive samples from one that reappears; capacity: object ids to reserve
  // room for. Throws std::invalid_argument for a velocity error that is negative or a sample
  // time that is not positive.
  ObjectTracker(double velocity_error, double sample_time, std::size_t capacity,
                bool tracked = true);

  // The estimates of m's objects, in m's order: position at the track's latest stamp, age the
  // time since it (s), velocity the centre of the velocity disc and velocity_bound its radius;
  // id, radius, height and acceleration as given. Valid until the next call.
  const Measurement& update(const Measurement& m);

  bool tracked() const { return tracked_; }
  // Whether the object's track started over at its last update (new, reappeared, inconsistent).
  bool restarted(int id) const;

 private:
  struct Frame {
    double stamp = 0.0;  // t - age (s)
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
  };
  struct Track {
    bool known = false;
    bool restarted = false;
    double last_seen = 0.0;                              // the sample of its last update (s)
    std::array<Frame, kWindow> frames{};                 // ring, the latest at `latest`
    std::size_t count = 0, latest = 0;                   // frames held, index of the latest
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // the velocity disc at the latest stamp
    double velocity_radius = 0.0;
  };
  // One object's estimate at time t.
  ObjectMeasurement estimate(const ObjectMeasurement& o, double t);
  void restart(Track& track, const ObjectMeasurement& o, double stamp) const;
  // Narrows the track to the new frame; false when the history is inconsistent with it.
  bool advance(Track& track, const ObjectMeasurement& o, double stamp, double a_max) const;

  double velocity_error_;
  double sample_time_;
  bool tracked_;
  std::vector<Track> tracks_;  // by object id
  Measurement out_;
};

}  // namespace rmpc::control
