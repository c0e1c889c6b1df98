// The reference problem paper-rmpc of docs/reference-problem.md: eq. (27) of the paper with
// its |u| terms written as epigraphs, and a progress term on the base rotation. A contract:
// variables, constraints, bounds, parameters and initial guess in exactly the spec's order.
//
// Stage k = 0 .. N-1 holds u_k (4), s_k (3), eps_k (1), x_{k+1} (4); its 13 constraints are the
// dynamics (4), the |u| epigraphs (6), reach (1), tightened floor (1) and ceiling (1).
// Parameters: x0 (4), theta_ref (1), z_req_0 .. z_req_{N-1} (N), R_eff (1).
#pragma once

#include <array>

#include "rmpc/config/arm_config.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/discretisation.h"
#include "rmpc/model/feasible_set.h"
#include "rmpc/nlp/nlp.h"

namespace rmpc::nlp {

struct PaperRmpcOptions {
  model::LinkLengths links;
  model::FeasibleSet feasible;  // joint and rate bounds, reach radius, floor, ceiling
  double dt = 0.1;
  int horizon = 20;
  std::array<double, 4> weights{1.0, 3.0, 5.0, 100.0};  // c1..c4
  double slack_max = 3.0;                               // 0 <= eps_k <= slack_max
  double progress_weight = 10.0;                        // w_theta
  // The dynamics constraints x_{k+1} = F(x_k, u_k): Euler (the paper's, and the reference
  // problem's) or RK4 of x' = u. Under the hold both are exact; RK4 only rounds differently.
  model::Integrator integrator = model::Integrator::kEuler;
};

inline constexpr int kPaperStageW = 12;
inline constexpr int kPaperStageG = 13;

// x_{k+1} of the stage dynamics, by the options' integrator.
model::Joints<codegen::Expr> dynamics(const PaperRmpcOptions& options,
                                      const model::Joints<codegen::Expr>& x,
                                      const model::Joints<codegen::Expr>& u);

// The options of an arm file, for the given horizon.
PaperRmpcOptions paper_rmpc_options(const config::ArmConfig& arm, int horizon);

// Throws std::invalid_argument for a horizon below 1 or a non-positive sample time.
Nlp paper_rmpc(const PaperRmpcOptions& options);

// The stage of paper_rmpc(options), for the horizon-loop package: x = x_k, w = (u_k, s_k, eps_k,
// x_{k+1}), q = (theta_ref, z_req_k, R_eff).
StageTemplate paper_rmpc_stage(const PaperRmpcOptions& options);

}  // namespace rmpc::nlp
