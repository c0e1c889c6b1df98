// Plant: the simulated arm's joints when it is driven through one of rmpc validate's actuator
// models (rmpc/model/actuator_model.h: a first-order lag of the rates, or a second-order rate loop
// with its acceleration limit) rather than following the commanded rates exactly. Integrated by
// the classical RK4 over each of the simulator's sub-steps, the command held.
#pragma once

#include "rmpc/model/actuator_model.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/fault_settings.h"

namespace rmpc::sim {

class Plant {
 public:
  // At rest at joints x0.
  Plant(const PlantFault& fault, const model::Joints<double>& x0);

  model::Joints<double> joints() const { return model::joints_of<double>(x_); }
  // Whether every joint's actual rate is below `rate` in magnitude (rad/s).
  bool rates_below(double rate) const;
  // Advances the state by h seconds with the rates u commanded.
  void advance(const model::Joints<double>& u, double h);

 private:
  model::ActuatorModel model_;
  model::ActuatorParameters<double> parameters_;
  model::StateVector<double> x_;
};

}  // namespace rmpc::sim
