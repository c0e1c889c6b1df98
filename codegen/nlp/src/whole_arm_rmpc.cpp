#include "rmpc/nlp/whole_arm_rmpc.h"

#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc_stages.h"

namespace rmpc::nlp {

using codegen::Expr;

namespace {

Expr horizontal_sq(const model::Vec3<Expr>& p) {
  return p[0] * p[0] + p[1] * p[1];
}

}  // namespace

Nlp whole_arm_rmpc(const model::RmpcOptions& o) {
  Nlp nlp = stage_problem("whole_arm_rmpc", o, kWholeArmStageW, kWholeArmStageG);
  const int n = o.horizon;

  const auto x0 = codegen::symbols("x0", 4);
  nlp.p = codegen::to_std(x0);
  nlp.p.push_back(Expr::symbol("theta_ref"));
  for (const char* block : {"z_req", "R_in", "R_out", "theta_lo", "theta_hi"})
    for (const Expr& e : codegen::symbols(block, n)) nlp.p.push_back(e);
  nlp.p_layout = state_parameters();
  const auto stage_parameter = [&](const char* name, int block, const char* meaning,
                                   const char* unit) {
    nlp.p_layout.push_back({name, 5 + block * n, 1, 1, meaning, unit});
  };
  stage_parameter("z_req", 0, "z_req_k, the floor P3 and P4 clear at the end of stage k", "m");
  stage_parameter("R_in", 1, "R_in_k, the radius about the base P2 and P3 stay within", "m");
  stage_parameter("R_out", 2, "R_out_k, the radius about the base P4 stays within", "m");
  stage_parameter("theta_lo", 3, "theta_lo_k, the least base rotation at the end of stage k",
                  "rad");
  stage_parameter("theta_hi", 4, "theta_hi_k, the greatest base rotation at the end of stage k",
                  "rad");
  // The g layout's meanings below spell the disks' share of the slack out.
  static_assert(kDiskSlackScale == 0.3, "the disk and reach rows' meanings say 0.3 eps_k");
  const auto stage_constraint = [&](const char* name, int offset, int size, const char* meaning,
                                    const char* unit) {
    nlp.g_layout.push_back({name, offset, kWholeArmStageG, size, meaning, unit});
  };
  stage_constraint("reach", 10, 1,
                   "x^2 + y^2 - (R_out_k + 0.3 eps_k)^2 <= 0 at P4 (end of stage k)", "m^2");
  stage_constraint("disk", 11, 2, "x^2 + y^2 - (R_in_k + 0.3 eps_k)^2 <= 0 at P3, then at P2",
                   "m^2");
  stage_constraint("floor", 13, 2, "z + eps_k - z_req_k >= 0 at P4, then at P3", "m");
  stage_constraint("ceiling", 15, 1, "z - z_max <= 0 at P4", "m");
  stage_constraint("workspace_floor", 16, 2, "z_min - z <= 0 at P4, then at P3 (no slack)", "m");
  stage_constraint("workspace_reach", 18, 1, "x^2 + y^2 - R_arm^2 <= 0 at P4 (no slack)", "m^2");
  stage_constraint("theta", 19, 2,
                   "theta_{k+1} - theta_hi_k <= 0, then theta_lo_k - theta_{k+1} <= 0", "rad");

  // Stage k: q = (theta_ref, z_req_k, R_in_k, R_out_k, theta_lo_k, theta_hi_k).
  const Expr q_theta_ref = Expr::symbol("theta_ref"), z_req = Expr::symbol("z_req"),
             r_in = Expr::symbol("R_in"), r_out = Expr::symbol("R_out"),
             theta_lo = Expr::symbol("theta_lo"), theta_hi = Expr::symbol("theta_hi");
  RmpcStage stage(o, q_theta_ref, kRateWeightGrowth);
  const model::ArmPoints<Expr> pts = model::arm_points<Expr>(o.links, stage.x_next());
  // The objects' disks are the paper's state constraints X_r(k), softened by its slack eps_k as the
  // raised floor is (at a higher price a metre): a plan that cannot keep inside them in time keeps
  // as close as it can rather than leaving Ipopt a locally infeasible problem. The workspace X
  // (reach, floor, ceiling) has no slack (docs/decisions.md, "The workspace without slack").
  const Expr give = kDiskSlackScale * stage.eps();
  stage.constrain(model::reach_residual<Expr>(pts.p4, r_out + give), -kInf, 0.0);
  stage.constrain(horizontal_sq(pts.p3) - (r_in + give) * (r_in + give), -kInf, 0.0);
  stage.constrain(horizontal_sq(pts.p2) - (r_in + give) * (r_in + give), -kInf, 0.0);
  stage.constrain(pts.p4[2] + stage.eps() - z_req, 0.0, kInf);
  stage.constrain(pts.p3[2] + stage.eps() - z_req, 0.0, kInf);
  stage.constrain(model::ceiling_residual<Expr>(pts.p4, o.feasible.ceiling), -kInf, 0.0);
  // The slack lowers the raised floor over an object (eq. 27), never the workspace's own: z_min
  // is a table or the ground, which no plan may pass through.
  stage.constrain(model::floor_residual<Expr>(pts.p4, Expr(o.feasible.floor)), -kInf, 0.0);
  stage.constrain(model::floor_residual<Expr>(pts.p3, Expr(o.feasible.floor)), -kInf, 0.0);
  stage.constrain(model::reach_residual<Expr>(pts.p4, Expr(o.feasible.reach_radius)), -kInf, 0.0);
  stage.constrain(stage.x_next()[3] - theta_hi, -kInf, 0.0);
  stage.constrain(theta_lo - stage.x_next()[3], -kInf, 0.0);
  nlp.stage =
      stage.stage(nlp.name, {q_theta_ref, z_req, r_in, r_out, theta_lo, theta_hi},
                  {4, 5, 5 + n, 5 + 2 * n, 5 + 3 * n, 5 + 4 * n}, {0, 1, 1, 1, 1, 1}, nlp.p);
  instantiate_stages(nlp, rmpc_stage_variables);
  nlp.check();
  return nlp;
}

}  // namespace rmpc::nlp
