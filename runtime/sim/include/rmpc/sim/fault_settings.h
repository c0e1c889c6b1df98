// FaultSettings: the faults a scenario injects into its closed loop (the [faults] table, all of it
// optional: without it the loop is the paper's, bit for bit). Sensor faults are drawn from their
// own stream of the sensor's seed, the same number of draws each sample whatever is seen, so a
// run stays a function of its scenario and seed.
#pragma once

#include <vector>

#include "rmpc/model/actuator_model.h"

namespace rmpc::sim {

// No measurement for `samples` samples: of one object or of all (object = -1), starting at random
// (probability `rate` per sample) and at the given times (s).
struct DropoutFault {
  double rate = 0.0;
  int samples = 1;
  int object = -1;
  std::vector<double> times;
};

// Per object and sample, with probability `rate`: a frozen sensor repeats the object's previous
// report bit for bit for `samples` samples.
struct FrozenFault {
  double rate = 0.0;
  int samples = 1;
};

// Per object and sample, with probability `rate`: the position is off by `distance` (m) in a
// random direction, far beyond what the error bounds allow.
struct OutlierFault {
  double rate = 0.0;
  double distance = 5.0;
};

// Per sample, with probability `rate`: the frame is `extra` seconds older than the delay drawn
// in [delay_min, delay_max] (its age says so).
struct LateFault {
  double rate = 0.0;
  double extra = 0.0;
};

// The RMPC's k-th solves (0: none): failing without an answer, or taking longer than the budget.
struct SolverFault {
  int fail_every = 0;
  int slow_every = 0;
};

// The arm unlike the model the controllers plan on: the joints driven through an actuator model
// of rmpc validate (integrated by RK4 at the simulator's substeps), and noise on the measured
// joint angles (uniform in [-joint_noise, joint_noise] rad per joint and sample).
struct PlantFault {
  model::ActuatorModel actuator = model::ActuatorModel::kZeroOrderHold;
  model::ActuatorParameters<double> parameters;
  double joint_noise = 0.0;
};

struct FaultSettings {
  bool any = false;  // a [faults] table was given
  DropoutFault dropout;
  double missed_rate = 0.0;   // per object and sample: the detection is missed
  double invalid_rate = 0.0;  // per object and sample: the position is NaN or infinite
  OutlierFault outlier;
  FrozenFault frozen;
  // Each measured position off by up to this (m), uniform over the disc (exact without it).
  double position_noise = 0.0;
  // The sensor's velocity and height errors drawn within error_factor times delta_v and delta_z
  // (times [sensor] error_scale): above 1, beyond the bound the controllers assume.
  double error_factor = 1.0;
  // Every object moves speed_factor times faster than listed or drawn, along the same path (its
  // time in the scene shortened alike), while the controllers keep the scenario's speeds: their
  // robust invariant set Z and the guard's max_speed assume what the file says. The simulator
  // applies it (moving_objects, scenario.h).
  double speed_factor = 1.0;
  LateFault late;
  SolverFault solver;
  PlantFault plant;
};

}  // namespace rmpc::sim
