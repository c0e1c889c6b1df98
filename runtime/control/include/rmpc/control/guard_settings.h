// GuardSettings: what a controller's MeasurementGuard assumes of the objects and its sensor.
#pragma once

namespace rmpc::control {

struct GuardSettings {
  // The fastest an object is assumed to move (m/s): bounds the jump between two measurements and
  // grows the radius of an object predicted without a measurement.
  double max_speed = 2.0;
  double max_age = 0.5;  // a measurement older than this is refused (s)
  // An object predicted this long without a valid measurement makes a protective stop (s).
  double predict_limit = 1.0;
  // A jump up to this much beyond what max_speed allows is measurement noise (m).
  double position_tolerance = 0.1;
  // An object whose axis is predicted beyond this circle about the base has left it and is
  // forgotten (m): the sensor's detection radius.
  double detection_radius = 8.0;
};

}  // namespace rmpc::control
