// Measurement: what a controller sees at a sample. The arm's joints exactly; each object only
// through the sensor: its position exactly, its velocity and height with bounded errors
// (|w_v| <= delta_v, |w_z| <= delta_z, the paper's W), taken `age` seconds ago (the measurement
// delay), and its size and declared acceleration bound exactly. Controllers never see the
// simulator's truth.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {

struct ObjectMeasurement {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // axis on the floor, when measured (m)
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // (m/s)
  double height = 0.0;                                 // (m)
  double radius = 0.0;                                 // (m), known exactly
  // a_max, the bound its motion model declares (m/s^2), known as its radius is: a prediction t
  // ahead grows by a_max t^2 / 2 besides velocity_bound t (0: the paper's constant velocity).
  double acceleration = 0.0;
  double age = 0.0;  // how long ago it was measured (s): predict from t - age
  // |true velocity - velocity| <= velocity_bound (m/s): set by an ObjectTracker (delta_v for a
  // single measurement, less once the object's history narrows it); the sensor leaves it 0.
  double velocity_bound = 0.0;
};

struct Measurement {
  double t = 0.0;  // (s)
  model::Joints<double> x = model::Joints<double>::Zero();
  std::vector<ObjectMeasurement> objects;  // those inside the detection circle
};

}  // namespace rmpc::control
