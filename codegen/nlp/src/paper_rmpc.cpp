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
  nlp.p = codegen::to_std(x0);
  nlp.p.push_back(Expr::symbol("theta_ref"));
  for (const Expr& z : codegen::symbols("z_req", n)) nlp.p.push_back(z);
  nlp.p.push_back(Expr::symbol("R_eff"));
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

  // Stage k: q = (theta_ref, z_req_k, R_eff).
  const Expr q_theta_ref = Expr::symbol("theta_ref"), q_z_req = Expr::symbol("z_req"),
             q_r_eff = Expr::symbol("R_eff");
  RmpcStage stage(o, q_theta_ref, 0.0);
  const model::Vec3<Expr> p4 = model::end_effector<Expr>(o.links, stage.x_next());
  stage.constrain(model::reach_residual<Expr>(p4, q_r_eff), -kInf, 0.0);
  stage.constrain(p4[2] + stage.eps() - q_z_req, 0.0, kInf);
  stage.constrain(model::ceiling_residual<Expr>(p4, o.feasible.ceiling), -kInf, 0.0);
  nlp.stage =
      stage.stage(nlp.name, {q_theta_ref, q_z_req, q_r_eff}, {4, 5, 5 + n}, {0, 1, 0}, nlp.p);
  instantiate_stages(nlp, rmpc_stage_variables);
  nlp.check();
  return nlp;
}

}  // namespace rmpc::nlp
