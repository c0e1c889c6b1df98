#include "package_tnlp.h"

#include <algorithm>
#include <cmath>

namespace rmpc::solver {
namespace {

using Clock = std::chrono::steady_clock;

// Ipopt's default nlp_lower/upper_bound_inf is -+1e19: anything beyond is "no bound".
constexpr double kIpoptInf = 2e19;

double ipopt_bound(double v) {
  return std::isinf(v) ? std::copysign(kIpoptInf, v) : v;
}

void triplets(const PackageFunction& f, std::vector<int>& rows, std::vector<int>& cols) {
  rows = f.row;
  cols.resize(f.row.size());
  for (int c = 0; c < f.cols; ++c)
    for (int k = f.colind[static_cast<std::size_t>(c)];
         k < f.colind[static_cast<std::size_t>(c) + 1]; ++k)
      cols[static_cast<std::size_t>(k)] = c;
}

// Adds the time since start to the adapter's account, minus what callbacks took meanwhile.
class AdapterTimer {
 public:
  AdapterTimer(double& adapter, const double& callbacks)
      : adapter_(adapter), callbacks_(callbacks), cb0_(callbacks), t0_(Clock::now()) {}
  ~AdapterTimer() {
    adapter_ += std::chrono::duration<double>(Clock::now() - t0_).count() - (callbacks_ - cb0_);
  }
  AdapterTimer(const AdapterTimer&) = delete;
  AdapterTimer& operator=(const AdapterTimer&) = delete;

 private:
  double& adapter_;
  const double& callbacks_;
  double cb0_;
  Clock::time_point t0_;
};

}  // namespace

PackageTnlp::PackageTnlp(const SolverPackage& package)
    : pkg_(package), work_(static_cast<std::size_t>(std::max(1, package.max_work_size()))) {
  triplets(pkg_.jac_g(), jac_row_, jac_col_);
  triplets(pkg_.hess_l(), hess_row_, hess_col_);
  const auto nw = static_cast<std::size_t>(pkg_.n_w());
  solution_.w.resize(nw);
  solution_.z_l.resize(nw);
  solution_.z_u.resize(nw);
  solution_.lambda.resize(static_cast<std::size_t>(pkg_.n_g()));
}

bool PackageTnlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                                        const Ipopt::IpoptData*,
                                        Ipopt::IpoptCalculatedQuantities*) {
  // Called before Ipopt's convergence test of iteration `iter`: a solve that converges at the
  // limit's last iteration is kept.
  if (iteration_limit_ && iter > *iteration_limit_) {
    stopped_by_ = Stop::kIterationLimit;
    return false;
  }
  if (deadline_ && std::chrono::steady_clock::now() > *deadline_) {
    stopped_by_ = Stop::kDeadline;
    return false;
  }
  return true;
}

void PackageTnlp::reset_timers() {
  callback_s_ = adapter_s_ = 0.0;
  calls_ = 0;
  stopped_by_ = Stop::kNone;
}

void PackageTnlp::call(const PackageFunction& fn, const double** arg, double* out) {
  const auto t0 = Clock::now();
  double* res[1] = {out};
  fn.eval(arg, res, work_.data());
  callback_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
  ++calls_;
}

bool PackageTnlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                               Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = pkg_.n_w();
  m = pkg_.n_g();
  nnz_jac_g = pkg_.jac_g().nnz();
  nnz_h_lag = pkg_.hess_l().nnz();
  index_style = C_STYLE;
  return true;
}

bool PackageTnlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                                  Ipopt::Index m, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  for (Ipopt::Index i = 0; i < n; ++i) {
    x_l[i] = ipopt_bound(pkg_.lbw()[i]);
    x_u[i] = ipopt_bound(pkg_.ubw()[i]);
  }
  for (Ipopt::Index j = 0; j < m; ++j) {
    g_l[j] = ipopt_bound(pkg_.lbg()[j]);
    g_u[j] = ipopt_bound(pkg_.ubg()[j]);
  }
  return true;
}

bool PackageTnlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                     Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                                     bool init_lambda, Ipopt::Number* lambda) {
  AdapterTimer timer(adapter_s_, callback_s_);
  if (init_x) {
    if (start_) {
      std::copy_n(start_->w.data(), n, x);
    } else {
      const double* arg[1] = {p_};
      call(pkg_.w0(), arg, x);
    }
  }
  if (init_z || init_lambda) {
    if (!start_) return false;  // Ipopt asks for multipliers only with warm_start_init_point
    if (init_z) {
      std::copy_n(start_->z_l.data(), n, z_L);
      std::copy_n(start_->z_u.data(), n, z_U);
    }
    if (init_lambda) std::copy_n(start_->lambda.data(), m, lambda);
  }
  return true;
}

bool PackageTnlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  AdapterTimer timer(adapter_s_, callback_s_);
  const double* arg[2] = {x, p_};
  call(pkg_.f(), arg, &obj_value);
  return std::isfinite(obj_value);
}

bool PackageTnlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  AdapterTimer timer(adapter_s_, callback_s_);
  const double* arg[2] = {x, p_};
  call(pkg_.grad_f(), arg, grad_f);
  return true;
}

bool PackageTnlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                         Ipopt::Number* g) {
  AdapterTimer timer(adapter_s_, callback_s_);
  const double* arg[2] = {x, p_};
  call(pkg_.g(), arg, g);
  return true;
}

bool PackageTnlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                             Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                             Ipopt::Number* values) {
  AdapterTimer timer(adapter_s_, callback_s_);
  if (!values) {
    std::copy_n(jac_row_.data(), nele_jac, iRow);
    std::copy_n(jac_col_.data(), nele_jac, jCol);
    return true;
  }
  const double* arg[2] = {x, p_};
  call(pkg_.jac_g(), arg, values);
  return true;
}

bool PackageTnlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
                         Ipopt::Index, const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess,
                         Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  AdapterTimer timer(adapter_s_, callback_s_);
  if (!values) {
    std::copy_n(hess_row_.data(), nele_hess, iRow);
    std::copy_n(hess_col_.data(), nele_hess, jCol);
    return true;
  }
  const double* arg[4] = {x, p_, &obj_factor, lambda};
  call(pkg_.hess_l(), arg, values);
  return true;
}

void PackageTnlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                    const Ipopt::Number* z_L, const Ipopt::Number* z_U,
                                    Ipopt::Index m, const Ipopt::Number*,
                                    const Ipopt::Number* lambda, Ipopt::Number obj_value,
                                    const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  AdapterTimer timer(adapter_s_, callback_s_);
  std::copy_n(x, n, solution_.w.begin());
  std::copy_n(z_L, n, solution_.z_l.begin());
  std::copy_n(z_U, n, solution_.z_u.begin());
  std::copy_n(lambda, m, solution_.lambda.begin());
  solution_.objective = obj_value;
}

}  // namespace rmpc::solver
