// MeasurementGuard: the check between the sensor and a controller. Each object's measurement is
// refused when it is not finite, older than max_age, a bit-for-bit repeat of the previous report
// (a frozen sensor), or farther from the last valid one than max_speed allows over the time
// between the two (plus position_tolerance). An object known from a valid measurement but not
// measured validly now is predicted from that measurement: the controllers extrapolate it over
// its age as usual, and its radius grows by max_speed times the time since, so the prediction
// covers wherever it may have gone. The prediction is no longer sound once that time exceeds
// predict_limit, or when an object is reported with no valid measurement of it ever: then
// stop() names the cause and the controller makes a protective stop. An object is forgotten when
// it may have left the detection circle: no longer reported while its last valid measurement,
// grown at max_speed over its age and a sample, reached the circle, or predicted beyond it. One
// measured validly again after it was lost or forgotten starts afresh (no jump check against a
// state too old to trust).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rmpc/control/command.h"
#include "rmpc/control/guard_event.h"
#include "rmpc/control/guard_settings.h"
#include "rmpc/control/measurement.h"

namespace rmpc::control {

// The object ids a controller's guard reserves room for; more grow its tables once each.
inline constexpr std::size_t kGuardCapacity = 64;

class MeasurementGuard {
 public:
  // capacity: object ids to reserve room for (step() then does not allocate below it).
  // Throws std::invalid_argument for a setting that is not positive (position_tolerance: negative).
  MeasurementGuard(const GuardSettings& settings, std::size_t capacity);

  // The measurement the controller is to use: the valid objects as measured, then the
  // predicted ones. Valid until the next call.
  const Measurement& filter(const Measurement& m);
  // After filter(): StopCause::kNone, or why the arm must stop.
  StopCause stop() const { return stop_; }
  std::span<const GuardEvent> events() const { return events_; }
  const GuardSettings& settings() const { return settings_; }

 private:
  struct Track {
    bool valid = false;       // a valid measurement is known
    bool lost = false;        // predicted beyond predict_limit: the next valid one starts afresh
    bool fresh = false;       // measured validly at this sample
    bool reported = false;    // reported at this sample, validly or not
    bool predicting = false;  // predicted at the sample before
    bool has_raw = false;
    ObjectMeasurement last;  // the last valid measurement
    double t_last = 0.0;     // the sample at which it was taken (s)
    ObjectMeasurement raw;   // the last report, valid or not (for the repeat check)
  };
  bool check(Track& track, const ObjectMeasurement& o, double t);
  void predict(int id, Track& track, double t);

  GuardSettings settings_;
  std::vector<Track> tracks_;  // by object id
  Measurement out_;
  std::vector<GuardEvent> events_;
  StopCause stop_ = StopCause::kNone;
};

}  // namespace rmpc::control
