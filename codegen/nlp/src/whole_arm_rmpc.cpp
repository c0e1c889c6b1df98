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

  RmpcStages stages(nlp, o, x0);
  for (int k = 0; k < n; ++k) {
    const RmpcStages::Stage st = stages.next(k, theta_ref, 1.0 + kRateWeightGrowth * k);
    const model::ArmPoints<Expr> pts = model::arm_points<Expr>(o.links, st.x_next);
    stages.constrain(model::reach_residual<Expr>(pts.p4, r_out[k]), -kInf, 0.0);
    stages.constrain(horizontal_sq(pts.p3) - r_in[k] * r_in[k], -kInf, 0.0);
    stages.constrain(horizontal_sq(pts.p2) - r_in[k] * r_in[k], -kInf, 0.0);
    stages.constrain(pts.p4[2] + st.eps - z_req[k], 0.0, kInf);
    stages.constrain(pts.p3[2] + st.eps - z_req[k], 0.0, kInf);
    stages.constrain(model::ceiling_residual<Expr>(pts.p4, o.feasible.ceiling), -kInf, 0.0);
    stages.constrain(st.x_next[3] - theta_hi[k], -kInf, 0.0);
    stages.constrain(theta_lo[k] - st.x_next[3], -kInf, 0.0);
  }
  nlp.check();
  return nlp;
}

}  // namespace rmpc::nlp
