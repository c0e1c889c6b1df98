#include "rmpc/nlp/whole_arm_rmpc.h"

#include <stdexcept>
#include <string>

#include "rmpc/codegen/expr_num_traits.h"

namespace rmpc::nlp {

using codegen::Expr;

namespace {

Expr horizontal_sq(const model::Vec3<Expr>& p) {
  return p[0] * p[0] + p[1] * p[1];
}

}  // namespace

Nlp whole_arm_rmpc(const PaperRmpcOptions& o) {
  if (o.horizon < 1)
    throw std::invalid_argument("whole_arm_rmpc: horizon " + std::to_string(o.horizon) +
                                " is below 1");
  if (!(o.dt > 0)) throw std::invalid_argument("whole_arm_rmpc: sample time must be positive");
  const int n = o.horizon;
  Nlp nlp;
  nlp.name = "whole_arm_rmpc";
  nlp.horizon = n;
  nlp.stage_w = kWholeArmStageW;
  nlp.stage_g = kWholeArmStageG;

  const auto x0 = codegen::symbols("x0", 4);
  const Expr theta_ref = Expr::symbol("theta_ref");
  const auto z_req = codegen::symbols("z_req", n);
  const auto r_in = codegen::symbols("R_in", n);
  const auto r_out = codegen::symbols("R_out", n);
  const auto theta_lo = codegen::symbols("theta_lo", n);
  const auto theta_hi = codegen::symbols("theta_hi", n);
  nlp.p = codegen::to_std(x0);
  nlp.p.push_back(theta_ref);
  for (const auto* block : {&z_req, &r_in, &r_out, &theta_lo, &theta_hi})
    for (int k = 0; k < n; ++k) nlp.p.push_back((*block)[k]);
  nlp.p_layout = {{"x0", 0, 4},
                  {"theta_ref", 4, 1},
                  {"z_req", 5, n},
                  {"R_in", 5 + n, n},
                  {"R_out", 5 + 2 * n, n},
                  {"theta_lo", 5 + 3 * n, n},
                  {"theta_hi", 5 + 4 * n, n}};

  const auto& c = o.weights;
  model::Joints<Expr> x = x0;
  nlp.f = 0.0;
  auto bound = [&](const Expr& v, double lo, double hi, const Expr& guess) {
    nlp.w.push_back(v);
    nlp.lbw.push_back(lo);
    nlp.ubw.push_back(hi);
    nlp.w0.push_back(guess);
  };
  auto constrain = [&](const Expr& e, double lo, double hi) {
    nlp.g.push_back(e);
    nlp.lbg.push_back(lo);
    nlp.ubg.push_back(hi);
  };
  for (int k = 0; k < n; ++k) {
    const std::string sk = std::to_string(k);
    const auto u = codegen::symbols("u" + sk, 4);
    const auto s = codegen::symbols("s" + sk, 3);
    const Expr eps = Expr::symbol("eps" + sk);
    const auto xn = codegen::symbols("x" + std::to_string(k + 1), 4);
    for (int i = 0; i < 4; ++i)
      bound(u[i], o.feasible.rates[i].lower, o.feasible.rates[i].upper, 0.0);
    for (int i = 0; i < 3; ++i) bound(s[i], 0.0, kInf, 0.0);
    bound(eps, 0.0, o.slack_max, 0.0);
    for (int i = 0; i < 4; ++i)
      bound(xn[i], o.feasible.joints[i].lower, o.feasible.joints[i].upper, x0[i]);

    nlp.f += c[0] * s[0] + c[1] * s[1] + c[2] * s[2] + c[3] * eps +
             o.progress_weight * codegen::sqr(xn[3] - theta_ref);

    const model::Joints<Expr> next = model::euler_step<Expr>(x, u, o.dt);
    for (int i = 0; i < 4; ++i) constrain(xn[i] - next[i], 0.0, 0.0);
    for (int i = 0; i < 3; ++i) {
      constrain(u[i] - s[i], -kInf, 0.0);
      constrain(-u[i] - s[i], -kInf, 0.0);
    }
    const model::ArmPoints<Expr> pts = model::arm_points<Expr>(o.links, model::Joints<Expr>(xn));
    constrain(model::reach_residual<Expr>(pts.p4, r_out[k]), -kInf, 0.0);
    constrain(horizontal_sq(pts.p3) - r_in[k] * r_in[k], -kInf, 0.0);
    constrain(horizontal_sq(pts.p2) - r_in[k] * r_in[k], -kInf, 0.0);
    constrain(pts.p4[2] + eps - z_req[k], 0.0, kInf);
    constrain(pts.p3[2] + eps - z_req[k], 0.0, kInf);
    constrain(model::ceiling_residual<Expr>(pts.p4, o.feasible.ceiling), -kInf, 0.0);
    constrain(xn[3] - theta_hi[k], -kInf, 0.0);
    constrain(theta_lo[k] - xn[3], -kInf, 0.0);
    x = xn;
  }
  nlp.check();
  return nlp;
}

}  // namespace rmpc::nlp
