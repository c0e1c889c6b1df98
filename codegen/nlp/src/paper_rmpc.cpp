#include "rmpc/nlp/paper_rmpc.h"

#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc_stages.h"

namespace rmpc::nlp {

using codegen::Expr;

model::Joints<Expr> dynamics(const model::RmpcOptions& o, const model::Joints<Expr>& x,
                             const model::Joints<Expr>& u) {
  if (o.integrator == model::Integrator::kEuler) return model::euler_step<Expr>(x, u, o.dt);
  const auto rates = [](const model::Joints<Expr>&, const model::Joints<Expr>& v) { return v; };
  return model::rk4_discretisation(rates, x, u, o.dt);
}

Nlp paper_rmpc(const model::RmpcOptions& o) {
  Nlp nlp = stage_problem("paper_rmpc", o, kPaperStageW, kPaperStageG);
  const int n = o.horizon;

  const auto x0 = codegen::symbols("x0", 4);
  const Expr theta_ref = Expr::symbol("theta_ref");
  const auto z_req = codegen::symbols("z_req", n);
  const Expr r_eff = Expr::symbol("R_eff");
  nlp.p = codegen::to_std(x0);
  nlp.p.push_back(theta_ref);
  for (int k = 0; k < n; ++k) nlp.p.push_back(z_req[k]);
  nlp.p.push_back(r_eff);
  nlp.p_layout = state_parameters();
  nlp.p_layout.push_back({"z_req", 5, 1, 1,
                          "z_req_k, the floor the end effector clears at the end of stage k "
                          "(z_min, or an object's height + delta_z)",
                          "m"});
  nlp.p_layout.push_back(
      {"R_eff", 5 + n, 0, 1, "R_eff, the tightened reach radius R_arm - delta_v dt", "m"});
  nlp.g_layout.push_back(
      {"reach", 10, kPaperStageG, 1, "x^2 + y^2 - R_eff^2 <= 0 at P4 (end of stage k)", "m^2"});
  nlp.g_layout.push_back(
      {"floor", 11, kPaperStageG, 1, "z + eps_k - z_req_k >= 0 at P4 (end of stage k)", "m"});
  nlp.g_layout.push_back(
      {"ceiling", 12, kPaperStageG, 1, "z - z_max <= 0 at P4 (end of stage k)", "m"});

  RmpcStages stages(nlp, o, x0);
  for (int k = 0; k < n; ++k) {
    const RmpcStages::Stage st = stages.next(k, theta_ref);
    const model::Vec3<Expr> p4 = model::end_effector<Expr>(o.links, st.x_next);
    stages.constrain(model::reach_residual<Expr>(p4, r_eff), -kInf, 0.0);
    stages.constrain(p4[2] + st.eps - z_req[k], 0.0, kInf);
    stages.constrain(model::ceiling_residual<Expr>(p4, o.feasible.ceiling), -kInf, 0.0);
  }
  nlp.check();
  return nlp;
}

StageTemplate paper_rmpc_stage(const model::RmpcOptions& o) {
  check_options("paper_rmpc", o);
  // The equations of one stage of paper_rmpc(), in the same order.
  StageTemplate t;
  const auto x = codegen::symbols("x", 4);
  const auto u = codegen::symbols("u", 4);
  const auto s = codegen::symbols("s", 3);
  const Expr eps = Expr::symbol("eps");
  const auto xn = codegen::symbols("x_next", 4);
  const Expr theta_ref = Expr::symbol("theta_ref");
  const Expr z_req = Expr::symbol("z_req");
  const Expr r_eff = Expr::symbol("R_eff");
  t.x = codegen::to_std(x);
  t.w = codegen::to_std(u);
  for (int i = 0; i < 3; ++i) t.w.push_back(s[i]);
  t.w.push_back(eps);
  for (int i = 0; i < 4; ++i) t.w.push_back(xn[i]);
  t.q = {theta_ref, z_req, r_eff};
  const auto& c = o.weights;
  t.f = c[0] * s[0] + c[1] * s[1] + c[2] * s[2] + c[3] * eps +
        o.progress_weight * codegen::sqr(xn[3] - theta_ref);
  const model::Joints<Expr> next = dynamics(o, model::Joints<Expr>(x), u);
  for (int i = 0; i < 4; ++i) t.g.push_back(xn[i] - next[i]);
  for (int i = 0; i < 3; ++i) {
    t.g.push_back(u[i] - s[i]);
    t.g.push_back(-u[i] - s[i]);
  }
  const model::Vec3<Expr> p4 = model::end_effector<Expr>(o.links, model::Joints<Expr>(xn));
  t.g.push_back(model::reach_residual<Expr>(p4, r_eff));
  t.g.push_back(p4[2] + eps - z_req);
  t.g.push_back(model::ceiling_residual<Expr>(p4, o.feasible.ceiling));
  t.x_in_w = 8;
  t.x0_in_p = 0;
  t.q_offset = {4, 5, 5 + o.horizon};
  t.q_stride = {0, 1, 0};
  return t;
}

}  // namespace rmpc::nlp
