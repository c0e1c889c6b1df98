#include "rmpc/validate/cvode_integrator.h"

#include <cvodes/cvodes.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace rmpc::validate {

struct CvodeIntegrator::Memory {
  const ActuatorFunctions* f = nullptr;
  int n = 0;
  Joints u = Joints::Zero();
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, dky = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* cvode = nullptr;
  N_Vector* ys = nullptr;  // sensitivities, made on first use
  bool sens_on = false;
  long steps = 0;
  std::string last_error;
  Eigen::MatrixXd f_x, f_u;  // scratch of the sensitivity right-hand side

  void check(int flag, const char* what) const {
    if (flag >= 0) return;
    char* name = CVodeGetReturnFlagName(flag);
    const std::string text = fmt::format("CVODE {} failed ({}): {}", what, name, last_error);
    std::free(name);
    throw std::runtime_error(text);
  }

  // CVODE given a NaN or an infinity fails deep inside with a message about its step size; the
  // input is refused here instead.
  void check_input(const State& x, const Joints& command, double dt) const {
    if (x.size() != n)
      throw std::invalid_argument(
          fmt::format("CvodeIntegrator: state of size {}, the model has {}", x.size(), n));
    if (!x.allFinite())
      throw std::invalid_argument("CvodeIntegrator: the initial state is not finite");
    if (!command.allFinite())
      throw std::invalid_argument("CvodeIntegrator: the command is not finite");
    if (!(dt > 0.0 && std::isfinite(dt)))
      throw std::invalid_argument(
          fmt::format("CvodeIntegrator: the sample time {} s is not positive and finite", dt));
  }

  ~Memory() {
    if (ys) N_VDestroyVectorArray(ys, n + 4);
    if (cvode) CVodeFree(&cvode);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (dky) N_VDestroy(dky);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {

int rhs(realtype, N_Vector y, N_Vector ydot, void* data) {
  auto* m = static_cast<CvodeIntegrator::Memory*>(data);
  m->f->rhs(N_VGetArrayPointer(y), m->u, N_VGetArrayPointer(ydot));
  return 0;
}

int jacobian(realtype, N_Vector y, N_Vector, SUNMatrix jac, void* data, N_Vector, N_Vector,
             N_Vector) {
  auto* m = static_cast<CvodeIntegrator::Memory*>(data);
  double f[12];
  m->f->rhs(N_VGetArrayPointer(y), m->u, f, &m->f_x);
  // SUNDenseMatrix is column-major like Eigen's default.
  Eigen::Map<Eigen::MatrixXd>(SM_DATA_D(jac), m->n, m->n) = m->f_x;
  return 0;
}

// s_i' = f_x s_i + df/dp_i, with p = (x(0), u): only the last four have a df/dp.
int sensitivity_rhs(int ns, realtype, N_Vector y, N_Vector, N_Vector* ys, N_Vector* ysdot,
                    void* data, N_Vector, N_Vector) {
  auto* m = static_cast<CvodeIntegrator::Memory*>(data);
  double f[12];
  m->f->rhs(N_VGetArrayPointer(y), m->u, f, &m->f_x, &m->f_u);
  for (int i = 0; i < ns; ++i) {
    Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(ysdot[i]), m->n);
    out = m->f_x * Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(ys[i]), m->n);
    if (i >= m->n) out += m->f_u.col(i - m->n);
  }
  return 0;
}

void error_handler(int, const char* module, const char* function, char* msg, void* data) {
  static_cast<CvodeIntegrator::Memory*>(data)->last_error =
      fmt::format("{} in {}: {}", module, function, msg);
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(const ActuatorFunctions& functions, const CvodeOptions& options)
    : m_(std::make_unique<Memory>()) {
  if (!(options.rtol > 0.0) || !(options.atol > 0.0))
    throw std::invalid_argument(fmt::format("CVODE tolerances must be positive (rtol {}, atol {})",
                                            options.rtol, options.atol));
  Memory& m = *m_;
  m.f = &functions;
  m.n = functions.states();
  if (SUNContext_Create(nullptr, &m.ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  m.y = N_VNew_Serial(m.n, m.ctx);
  m.dky = N_VNew_Serial(m.n, m.ctx);
  m.a = SUNDenseMatrix(m.n, m.n, m.ctx);
  m.ls = SUNLinSol_Dense(m.y, m.a, m.ctx);
  m.cvode = CVodeCreate(options.method == CvodeOptions::Method::kBdf ? CV_BDF : CV_ADAMS, m.ctx);
  if (!m.y || !m.dky || !m.a || !m.ls || !m.cvode)
    throw std::runtime_error("cannot allocate CVODE's memory");
  m.f_x.setZero(m.n, m.n);
  m.f_u.setZero(m.n, 4);
  N_VConst(0.0, m.y);
  m.check(CVodeSetErrHandlerFn(m.cvode, error_handler, &m), "SetErrHandlerFn");
  m.check(CVodeInit(m.cvode, rhs, 0.0, m.y), "Init");
  m.check(CVodeSetUserData(m.cvode, &m), "SetUserData");
  m.check(CVodeSStolerances(m.cvode, options.rtol, options.atol), "SStolerances");
  m.check(CVodeSetLinearSolver(m.cvode, m.ls, m.a), "SetLinearSolver");
  m.check(CVodeSetJacFn(m.cvode, jacobian), "SetJacFn");
  m.check(CVodeSetMaxNumSteps(m.cvode, options.max_steps), "SetMaxNumSteps");
}

CvodeIntegrator::~CvodeIntegrator() = default;

State CvodeIntegrator::sample(const State& x, const Joints& u, double dt, int points,
                              const DensePoint& dense) {
  Memory& m = *m_;
  m.check_input(x, u, dt);
  if (points > 0 && !dense)
    throw std::invalid_argument("CvodeIntegrator: dense points without a function to take them");
  m.u = u;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(m.y), m.n) = x;
  m.check(CVodeReInit(m.cvode, 0.0, m.y), "ReInit");
  if (m.sens_on) {
    m.check(CVodeSensToggleOff(m.cvode), "SensToggleOff");
    m.sens_on = false;
  }
  m.check(CVodeSetStopTime(m.cvode, dt), "SetStopTime");
  State xj(m.n);
  int j = 1;
  realtype t = 0.0;
  while (t < dt) {
    m.check(CVode(m.cvode, dt, m.y, &t, CV_ONE_STEP), "step");
    ++m.steps;
    // The dense points this step covers, from its interpolating polynomial.
    for (; j <= points && j * dt / points <= t * (1.0 + 1e-14); ++j) {
      const double tj = j == points ? t : j * dt / points;
      m.check(CVodeGetDky(m.cvode, tj, 0, m.dky), "GetDky");
      xj = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.dky), m.n);
      dense(tj, xj);
    }
  }
  // The last point, should rounding have kept it from the loop.
  if (j <= points) dense(t, Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.y), m.n));
  return Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.y), m.n);
}

State CvodeIntegrator::sample(const State& x, const Joints& u, double dt, Eigen::MatrixXd& s) {
  Memory& m = *m_;
  const int ns = m.n + 4;
  m.check_input(x, u, dt);
  m.u = u;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(m.y), m.n) = x;
  m.check(CVodeReInit(m.cvode, 0.0, m.y), "ReInit");
  const bool first = m.ys == nullptr;
  if (first) m.ys = N_VCloneVectorArray(ns, m.y);
  for (int i = 0; i < ns; ++i) {
    N_VConst(0.0, m.ys[i]);
    if (i < m.n) NV_Ith_S(m.ys[i], i) = 1.0;  // d x(0) / d x(0) = I, d x(0) / d u = 0
  }
  if (first) {
    m.check(CVodeSensInit(m.cvode, ns, CV_SIMULTANEOUS, sensitivity_rhs, m.ys), "SensInit");
    m.check(CVodeSensEEtolerances(m.cvode), "SensEEtolerances");
    m.check(CVodeSetSensErrCon(m.cvode, SUNTRUE), "SetSensErrCon");
  } else {
    m.check(CVodeSensReInit(m.cvode, CV_SIMULTANEOUS, m.ys), "SensReInit");
  }
  m.sens_on = true;
  m.check(CVodeSetStopTime(m.cvode, dt), "SetStopTime");
  realtype t = 0.0;
  m.check(CVode(m.cvode, dt, m.y, &t, CV_NORMAL), "integrate");
  m.check(CVodeGetSens(m.cvode, &t, m.ys), "GetSens");
  s.resize(m.n, ns);
  for (int i = 0; i < ns; ++i)
    s.col(i) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.ys[i]), m.n);
  long steps = 0;
  CVodeGetNumSteps(m.cvode, &steps);
  m.steps += steps;
  return Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.y), m.n);
}

long CvodeIntegrator::steps() const {
  return m_->steps;
}

}  // namespace rmpc::validate
