// What every RMPC formulation's stage holds, written once (RmpcStage): the variables u_k (4),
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
// the layout of a stage's variables and of its first 10 constraints (RmpcStage).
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

// Stage k's variables, named as their blocks of w: u{k} (4), s{k} (3), eps{k}, x{k+1} (4).
inline std::vector<codegen::Expr> rmpc_stage_variables(int k) {
  std::vector<codegen::Expr> w = codegen::to_std(codegen::symbols(fmt::format("u{}", k), 4));
  for (const codegen::Expr& s : codegen::symbols(fmt::format("s{}", k), 3)) w.push_back(s);
  w.push_back(codegen::Expr::symbol(fmt::format("eps{}", k)));
  for (const codegen::Expr& x : codegen::symbols(fmt::format("x{}", k + 1), 4)) w.push_back(x);
  return w;
}

// RmpcStage: one stage of an RMPC formulation, symbolic in the stage number k, the state x_k
// entering it, its variables and its parameters. It starts with what every formulation's stage
// holds: the objective term and the first 10 constraints; the formulation adds its geometry with
// constrain(), then takes the Stage.
class RmpcStage {
 public:
  // The |u| weights c1..c3 of stage k are scaled by 1 + rate_weight_growth k.
  RmpcStage(const model::RmpcOptions& o, const codegen::Expr& theta_ref, double rate_weight_growth)
      : o_(o) {
    using codegen::Expr;
    const Expr scale = 1.0 + rate_weight_growth * k_;
    const auto& c = o.weights;
    f_ = scale * c[0] * s_[0] + scale * c[1] * s_[1] + scale * c[2] * s_[2] + c[3] * eps_ +
         o.progress_weight * codegen::sqr(x_next_[3] - theta_ref);
    const model::Joints<Expr> stepped = dynamics(o, x_, u_);
    for (int i = 0; i < 4; ++i) constrain(x_next_[i] - stepped[i], 0.0, 0.0);
    for (int i = 0; i < 3; ++i) {
      constrain(u_[i] - s_[i], -kInf, 0.0);
      constrain(-u_[i] - s_[i], -kInf, 0.0);
    }
  }

  // x_{k+1}, the state at the end of the stage, and eps_k, its slack.
  const model::Joints<codegen::Expr>& x_next() const { return x_next_; }
  const codegen::Expr& eps() const { return eps_; }

  void constrain(const codegen::Expr& e, double lo, double hi) {
    g_.push_back(e);
    lbg_.push_back(lo);
    ubg_.push_back(hi);
  }

  // The Stage of the problem whose parameters start with x0 (4): q are the stage's parameter
  // symbols (theta_ref among them), each at p[q_offset + q_stride k]. The state is the last 4
  // variables; the initial guess is 0 but for x_{k+1} = x0.
  Stage stage(const std::string& name, const std::vector<codegen::Expr>& q,
              std::vector<int> q_offset, std::vector<int> q_stride,
              const std::vector<codegen::Expr>& p) const {
    using codegen::Expr;
    std::vector<Expr> w = codegen::to_std(u_);
    w.insert(w.end(), s_.begin(), s_.end());
    w.push_back(eps_);
    for (int i = 0; i < 4; ++i) w.push_back(x_next_[i]);
    Stage st{codegen::Function(name + "_stage",
                               {{"k", {k_}}, {"x", codegen::to_std(x_)}, {"w", w}, {"q", q}},
                               {{"f", f_}, {"g", g_}}),
             8,
             0,
             std::move(q_offset),
             std::move(q_stride),
             {},
             {},
             lbg_,
             ubg_,
             {}};
    const auto bound = [&](double lo, double hi, const Expr& guess) {
      st.lbw.push_back(lo);
      st.ubw.push_back(hi);
      st.w0.push_back(guess);
    };
    for (int i = 0; i < 4; ++i) bound(o_.feasible.rates[i].lower, o_.feasible.rates[i].upper, 0.0);
    for (int i = 0; i < 3; ++i) bound(0.0, kInf, 0.0);
    bound(0.0, o_.slack_max, 0.0);
    for (int i = 0; i < 4; ++i)
      bound(o_.feasible.joints[i].lower, o_.feasible.joints[i].upper,
            p[static_cast<std::size_t>(i)]);
    return st;
  }

 private:
  const model::RmpcOptions& o_;
  codegen::Expr k_ = codegen::Expr::symbol("k");
  model::Joints<codegen::Expr> x_ = codegen::symbols("x", 4);
  model::Joints<codegen::Expr> u_ = codegen::symbols("u", 4);
  codegen::ExprVector<> s_ = codegen::symbols("s", 3);
  codegen::Expr eps_ = codegen::Expr::symbol("eps");
  model::Joints<codegen::Expr> x_next_ = codegen::symbols("x_next", 4);
  codegen::Expr f_;
  std::vector<codegen::Expr> g_;
  std::vector<double> lbg_, ubg_;
};

}  // namespace rmpc::nlp
