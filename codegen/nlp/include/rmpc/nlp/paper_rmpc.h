// The reference problem paper-rmpc of docs/reference-problem.md: eq. (27) of the paper with
// its |u| terms written as epigraphs, and a progress term on the base rotation. A contract:
// variables, constraints, bounds, parameters and initial guess in exactly the spec's order.
//
// Stage k = 0 .. N-1 holds u_k (4), s_k (3), eps_k (1), x_{k+1} (4); its 13 constraints are the
// dynamics (4), the |u| epigraphs (6), reach (1), tightened floor (1) and ceiling (1).
// Parameters: x0 (4), theta_ref (1), z_req_0 .. z_req_{N-1} (N), R_eff (1).
#pragma once

#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/rmpc_options.h"
#include "rmpc/nlp/nlp.h"

namespace rmpc::nlp {

inline constexpr int kPaperStageW = 12;
inline constexpr int kPaperStageG = 13;

// x_{k+1} of the stage dynamics, by the options' integrator.
model::Joints<codegen::Expr> dynamics(const model::RmpcOptions& options,
                                      const model::Joints<codegen::Expr>& x,
                                      const model::Joints<codegen::Expr>& u);

// Its stage (Nlp::stage) has x = x_k, w = (u_k, s_k, eps_k, x_{k+1}), q = (theta_ref, z_req_k,
// R_eff). Throws std::invalid_argument for a horizon below 1 or a non-positive sample time.
Nlp paper_rmpc(const model::RmpcOptions& options);

}  // namespace rmpc::nlp
