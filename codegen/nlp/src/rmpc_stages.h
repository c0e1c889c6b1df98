// RmpcStages: what every RMPC formulation's stage holds, written once: the variables u_k (4),
// s_k (3), eps_k (1), x_{k+1} (4) with their bounds and initial guess, the objective term (eq. 27's
// weighted |u| as epigraphs, the slack, the progress term on theta), and the first 10 constraints
// (dynamics, then the |u| epigraphs). Each formulation adds its geometry after them.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/nlp/nlp.h"
#include "rmpc/nlp/paper_rmpc.h"

namespace rmpc::nlp {

// Throws std::invalid_argument, naming the problem, for a horizon below 1 or a non-positive
// sample time.
inline void check_options(const std::string& name, const model::RmpcOptions& o) {
  if (o.horizon < 1)
    throw std::invalid_argument(fmt::format("{}: horizon {} is below 1", name, o.horizon));
  if (!(o.dt > 0))
    throw std::invalid_argument(fmt::format("{}: sample time must be positive", name));
}

// An empty problem `name` at the options' horizon, with its stage sizes (check_options first),
// the layout of a stage's variables and of its first 10 constraints (RmpcStages::next).
inline Nlp stage_problem(const std::string& name, const model::RmpcOptions& o, int stage_w,
                         int stage_g) {
  check_options(name, o);
  Nlp nlp;
  nlp.name = name;
  nlp.horizon = o.horizon;
  nlp.stage_w = stage_w;
  nlp.stage_g = stage_g;
  nlp.w_layout = {
      {"u", 0, stage_w, 4,
       "u_k, the joint rates held over stage k (alpha', beta', gamma', theta'); u_0 is the command",
       "rad/s"},
      {"s", 4, stage_w, 3, "s_k, the bounds on |u_k| of alpha, beta, gamma (epigraph variables)",
       "rad/s"},
      {"eps", 7, stage_w, 1, "eps_k, the slack of stage k's floor constraints", "m"},
      {"x", 8, stage_w, 4,
       "x_{k+1}, the joint angles (alpha, beta, gamma, theta) at the end of stage k", "rad"}};
  nlp.g_layout = {
      {"dynamics", 0, stage_g, 4, "x_{k+1} - F(x_k, u_k) = 0, per joint", "rad"},
      {"abs_u", 4, stage_g, 6,
       "u_k,i - s_k,i <= 0 and -u_k,i - s_k,i <= 0 for alpha, beta, gamma, in pairs", "rad/s"}};
  return nlp;
}

// The parameters both formulations start p with.
inline std::vector<Block> state_parameters() {
  return {
      {"x0", 0, 0, 4, "x_0, the joint angles (alpha, beta, gamma, theta) the arm is at now", "rad"},
      {"theta_ref", 4, 0, 1, "theta_ref, the base rotation the progress term tracks", "rad"}};
}

class RmpcStages {
 public:
  struct Stage {
    model::Joints<codegen::Expr> x_next;
    codegen::Expr eps;
  };

  // Starts the stages at the parameter x0 of `nlp` (whose p the caller has laid out).
  RmpcStages(Nlp& nlp, const model::RmpcOptions& o, const model::Joints<codegen::Expr>& x0)
      : nlp_(nlp), o_(o), x_(x0), x0_(x0) {
    nlp_.f = 0.0;
  }

  // Stage k's variables, objective term and first 10 constraints; the next stage starts from
  // its x_{k+1}. The |u| weights c1..c3 are scaled by rate_weight_scale.
  Stage next(int k, const codegen::Expr& theta_ref, double rate_weight_scale = 1.0) {
    using codegen::Expr;
    const auto u = codegen::symbols(fmt::format("u{}", k), 4);
    const auto s = codegen::symbols(fmt::format("s{}", k), 3);
    const Expr eps = Expr::symbol(fmt::format("eps{}", k));
    const auto xn = codegen::symbols(fmt::format("x{}", k + 1), 4);
    for (int i = 0; i < 4; ++i)
      bound(u[i], o_.feasible.rates[i].lower, o_.feasible.rates[i].upper, 0.0);
    for (int i = 0; i < 3; ++i) bound(s[i], 0.0, kInf, 0.0);
    bound(eps, 0.0, o_.slack_max, 0.0);
    for (int i = 0; i < 4; ++i)
      bound(xn[i], o_.feasible.joints[i].lower, o_.feasible.joints[i].upper, x0_[i]);

    const auto& c = o_.weights;
    const double w = rate_weight_scale;
    nlp_.f += w * c[0] * s[0] + w * c[1] * s[1] + w * c[2] * s[2] + c[3] * eps +
              o_.progress_weight * codegen::sqr(xn[3] - theta_ref);

    const model::Joints<Expr> stepped = dynamics(o_, x_, u);
    for (int i = 0; i < 4; ++i) constrain(xn[i] - stepped[i], 0.0, 0.0);
    for (int i = 0; i < 3; ++i) {
      constrain(u[i] - s[i], -kInf, 0.0);
      constrain(-u[i] - s[i], -kInf, 0.0);
    }
    x_ = xn;
    return {model::Joints<Expr>(xn), eps};
  }

  void constrain(const codegen::Expr& e, double lo, double hi) {
    nlp_.g.push_back(e);
    nlp_.lbg.push_back(lo);
    nlp_.ubg.push_back(hi);
  }

 private:
  void bound(const codegen::Expr& v, double lo, double hi, const codegen::Expr& guess) {
    nlp_.w.push_back(v);
    nlp_.lbw.push_back(lo);
    nlp_.ubw.push_back(hi);
    nlp_.w0.push_back(guess);
  }

  Nlp& nlp_;
  const model::RmpcOptions& o_;
  model::Joints<codegen::Expr> x_, x0_;
};

}  // namespace rmpc::nlp
