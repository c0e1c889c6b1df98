// PackageTnlp: Ipopt's TNLP interface over a SolverPackage. Private to rmpc::solver.
#pragma once

#include <IpTNLP.hpp>

#include <chrono>
#include <optional>
#include <vector>

#include "rmpc/solver/nlp_solver.h"

namespace rmpc::solver {

class PackageTnlp : public Ipopt::TNLP {
 public:
  explicit PackageTnlp(const SolverPackage& package);

  // Set before each solve.
  void set_parameters(const double* p) { p_ = p; }
  void set_start(const Solution* start) { start_ = start; }
  void reset_timers();
  // Ipopt stops at the first iteration that ends after `deadline` (User_Requested_Stop); none
  // when unset.
  void set_deadline(std::optional<std::chrono::steady_clock::time_point> deadline) {
    deadline_ = deadline;
  }
  // Ipopt stops at the first iteration past `limit` (User_Requested_Stop); none when unset.
  void set_iteration_limit(std::optional<int> limit) { iteration_limit_ = limit; }
  // Which of the two stopped the last solve, if one did.
  enum class Stop { kNone, kDeadline, kIterationLimit };
  Stop stopped_by() const { return stopped_by_; }

  const Solution& solution() const { return solution_; }
  double callback_seconds() const { return callback_s_; }
  double adapter_seconds() const { return adapter_s_; }
  int callback_calls() const { return calls_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess,
              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu,
                             Ipopt::Number d_norm, Ipopt::Number regularization_size,
                             Ipopt::Number alpha_du, Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  // Runs one generated function, timing it as callback time.
  void call(const PackageFunction& fn, const double** arg, double* out);

  const SolverPackage& pkg_;
  const double* p_ = nullptr;
  const Solution* start_ = nullptr;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::optional<int> iteration_limit_;
  Stop stopped_by_ = Stop::kNone;
  std::vector<double> work_;
  std::vector<int> jac_row_, jac_col_, hess_row_, hess_col_;  // triplets of the CCS patterns
  Solution solution_;
  double callback_s_ = 0.0, adapter_s_ = 0.0;
  int calls_ = 0;
};

}  // namespace rmpc::solver
