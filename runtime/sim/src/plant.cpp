#include "rmpc/sim/plant.h"

#include "rmpc/model/discretisation.h"

namespace rmpc::sim {

Plant::Plant(const PlantFault& fault, const model::Joints<double>& x0)
    : model_(fault.actuator),
      parameters_(fault.parameters),
      x_(model::StateVector<double>::Zero(model::actuator_states(fault.actuator))) {
  x_.head<4>() = x0;
}

bool Plant::rates_below(double rate) const {
  if (x_.size() < 8) return true;  // the hold: the rates are the commanded ones
  return x_.segment<4>(4).lpNorm<Eigen::Infinity>() < rate;
}

void Plant::advance(const model::Joints<double>& u, double h) {
  const auto f = [&](const model::StateVector<double>& x, const model::Joints<double>& v) {
    return model::actuator_rhs<double>(model_, x, v, parameters_);
  };
  x_ = model::rk4_discretisation(f, x_, u, h);
}

}  // namespace rmpc::sim
