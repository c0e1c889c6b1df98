// CvodeIntegrator: the continuous truth of an actuator model, integrated with SUNDIALS CVODES
// (BDF or Adams, dense direct linear solver with the generated exact Jacobian). Integrates one
// sample at a time with the command held, restarting at each sample since the hold makes the
// right-hand side jump there, and gives the trajectory between samples from CVODE's own
// interpolating polynomial (CVodeGetDky), not from re-integration. With forward sensitivities
// (CVODES) it also gives the flow's Jacobian d x(t0 + dt) / d (x(t0), u).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "rmpc/validate/actuator_functions.h"

namespace rmpc::validate {

struct CvodeOptions {
  enum class Method { kBdf, kAdams };
  Method method = Method::kBdf;
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 100000;  // per sample
};

class CvodeIntegrator {
 public:
  // Called at the dense points of a sample: the time since its start and the state.
  using DensePoint = std::function<void(double t, const State& x)>;

  // Throws std::invalid_argument for tolerances that are not positive; the functions must
  // outlive the integrator.
  CvodeIntegrator(const ActuatorFunctions& functions, const CvodeOptions& options = {});
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // x(dt) from x(0) = x with u held. With points > 0, dense(t, x(t)) is called at
  // t = j dt / points, j = 1 .. points (the last one at dt). Throws std::invalid_argument for a
  // state or command that is not finite or a dt that is not positive, std::runtime_error with
  // CVODE's message when it fails.
  State sample(const State& x, const Joints& u, double dt, int points = 0,
               const DensePoint& dense = {});
  // The same, and s = d x(dt) / d (x(0), u), n x (n + 4), by forward sensitivities.
  State sample(const State& x, const Joints& u, double dt, Eigen::MatrixXd& s);

  long steps() const;  // CVODE's internal steps so far

  struct Memory;  // CVODE's objects and the callbacks' data (cvode_integrator.cpp)

 private:
  std::unique_ptr<Memory> m_;
};

}  // namespace rmpc::validate
