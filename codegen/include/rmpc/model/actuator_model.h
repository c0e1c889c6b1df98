// ActuatorModel: how the commanded joint rates u, held over each sample (zero-order hold), become
// joint motion in continuous time, for validating the Euler model of eqs. (4)-(10) against an
// integrator. Written once, templated on the scalar, like the arm: the generator emits its
// right-hand side and Jacobian as C (T = codegen::Expr) and tests evaluate it in double.
//
//   kZeroOrderHold  x = q (4):        q' = u. Euler is exact under the hold.
//   kFirstOrderLag  x = (q, r) (8):   q' = r, r' = (u - r) / tau: the actual rate r lags the
//                                     command with time constant tau.
//   kSecondOrder    x = (q, r, a) (12): q' = r, r' = sat(a), a' = omega^2 (u - r) - 2 zeta omega
//                                     sat(a): a rate loop of natural frequency omega and damping
//                                     zeta whose acceleration is limited to |r'| <= accel_max.
// The limit is the smooth saturation sat(a) = accel_max tanh(a / accel_max), not a clamp: a clamp
// makes the right-hand side non-smooth, which breaks the convergence orders the study measures
// and the exact Jacobian CVODE uses; below 0.3 accel_max the two differ by under 3%.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "rmpc/model/arm_kinematics.h"

namespace rmpc::model {

enum class ActuatorModel { kZeroOrderHold, kFirstOrderLag, kSecondOrder };

inline constexpr ActuatorModel kActuatorModels[] = {
    ActuatorModel::kZeroOrderHold, ActuatorModel::kFirstOrderLag, ActuatorModel::kSecondOrder};

// "zoh", "lag", "second-order": the names of the command line and the tables.
constexpr std::string_view actuator_name(ActuatorModel m) {
  switch (m) {
    case ActuatorModel::kZeroOrderHold:
      return "zoh";
    case ActuatorModel::kFirstOrderLag:
      return "lag";
    case ActuatorModel::kSecondOrder:
      return "second-order";
  }
  return "";
}

// The number of continuous states: the joints first, then rates, then accelerations.
constexpr int actuator_states(ActuatorModel m) {
  return m == ActuatorModel::kZeroOrderHold ? 4 : m == ActuatorModel::kFirstOrderLag ? 8 : 12;
}

template <class T>
struct ActuatorParameters {
  T tau = T(0.1);        // first-order lag's time constant (s)
  T omega = T(10.0);     // second-order rate loop's natural frequency (rad/s)
  T zeta = T(0.8);       // its damping ratio
  T accel_max = T(8.0);  // its acceleration limit (rad/s^2)
};

template <class T>
using StateVector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// x' = f(x, u) for the model's state x (actuator_states(m) entries).
template <class T>
StateVector<T> actuator_rhs(ActuatorModel m, const StateVector<T>& x, const Joints<T>& u,
                            const ActuatorParameters<T>& p) {
  using std::tanh;
  StateVector<T> dx(actuator_states(m));
  for (int i = 0; i < 4; ++i) {
    switch (m) {
      case ActuatorModel::kZeroOrderHold:
        dx[i] = u[i];
        break;
      case ActuatorModel::kFirstOrderLag:
        dx[i] = x[4 + i];
        dx[4 + i] = (u[i] - x[4 + i]) / p.tau;
        break;
      case ActuatorModel::kSecondOrder: {
        const T accel = p.accel_max * tanh(x[8 + i] / p.accel_max);
        dx[i] = x[4 + i];
        dx[4 + i] = accel;
        dx[8 + i] = p.omega * p.omega * (u[i] - x[4 + i]) - 2.0 * p.zeta * p.omega * accel;
        break;
      }
    }
  }
  return dx;
}

// The joints of a state.
template <class T>
Joints<T> joints_of(const StateVector<T>& x) {
  return x.template head<4>();
}

}  // namespace rmpc::model
