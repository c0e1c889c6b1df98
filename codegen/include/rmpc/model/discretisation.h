// Discretisation: one sample of a continuous model x' = f(x, u) with u held, by explicit Euler
// (the paper's eqs. 4-10) or the classical fourth-order Runge-Kutta method. Templated on the
// scalar and on the right-hand side, so the generator emits either for the RMPC and for the
// actuator models (rmpc/model/actuator_model.h). For the paper's kinematic model x' = u the two
// agree exactly: the hold makes Euler exact.
#pragma once

namespace rmpc::model {

enum class Integrator { kEuler, kRk4 };

// dt is a number, or a symbol when the sample time is an input of the generated code.
// x + dt f(x, u).
template <class Vector, class Input, class Rhs, class Step>
Vector euler_discretisation(const Rhs& f, const Vector& x, const Input& u, const Step& dt) {
  return x + dt * f(x, u);
}

// x + dt/6 (k1 + 2 k2 + 2 k3 + k4).
template <class Vector, class Input, class Rhs, class Step>
Vector rk4_discretisation(const Rhs& f, const Vector& x, const Input& u, const Step& dt) {
  const Vector k1 = f(x, u);
  const Vector k2 = f(Vector(x + (0.5 * dt) * k1), u);
  const Vector k3 = f(Vector(x + (0.5 * dt) * k2), u);
  const Vector k4 = f(Vector(x + dt * k3), u);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace rmpc::model
