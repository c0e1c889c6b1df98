// The whole-arm RMPC (`whole-arm-rmpc`): the closed loop's richer formulation of eq. (27). The
// paper constrains only the end effector P4; here every link is kept clear of the objects by two
// per-stage constraints that are sufficient for the whole arm and cheap to solve:
//  - a disk about the base: P2 and P3 (so links L1 and L2) within radius R_in_k, P4 within
//    R_out_k, each with the paper's slack eps_k. An object whose grown footprint lies outside
//    radius R (as seen from the base) can then not touch L1 or L2, nor L3 when P4 is inside R too
//    (the disk is convex);
//  - a raised floor for P3 and P4 (so all of L3), z >= z_req_k with the paper's slack eps_k:
//    with L1 and L2 inside the disk, L3 may then pass over an object lower than z_req_k; and
//    the workspace's floor z >= z_min for both, with no slack;
//  - an interval theta_lo_k <= theta_{k+1} <= theta_hi_k for the base rotation: the arm does not
//    turn into an object's sector before it can have retracted or lifted for it.
// The controller sets, per stage and object: "fly over" (R_in at the object's inner edge, the
// floor above it) when the arm can lift L3 above it, else "retract" (R_in = R_out at its inner
// edge). With no object, R_in = R_out = R_eff and z_req = z_min: the reference problem's set.
//
// Variables as paper-rmpc: stage k holds u_k (4), s_k (3), eps_k (1), x_{k+1} (4). Its 21
// constraints: dynamics (4), |u| epigraphs (6), reach of P4 <= R_out_k + 0.3 eps_k (1), of P3 and
// P2 <= R_in_k + 0.3 eps_k (2), floor of P4 and P3 (2), ceiling of P4 (1), workspace floor of P4
// and P3 (2), workspace reach of P4 <= R_arm (1), theta <= theta_hi_k and >= theta_lo_k (2). The
// slack softens what the objects ask (X_r(k): the disks and the raised floor), never the workspace
// X. Parameters: x0 (4), theta_ref (1), z_req (N), R_in (N), R_out (N), theta_lo (N), theta_hi (N).
// Bounds and initial guess as paper-rmpc; so is the objective, but for the |u| weights of stage
// k, c_i (1 + kRateWeightGrowth k): eq. (27)'s |u| terms cost a motion the same whenever it is
// made, so a plan may put off lifting or pulling in to its last stages, and each new plan puts it
// off again. Growing weights make the plan move now, which leaves more clearance for the same
// completion times (docs/decisions.md, "Growing rate weights").
#pragma once

#include "rmpc/nlp/nlp.h"
#include "rmpc/nlp/paper_rmpc.h"

namespace rmpc::nlp {

inline constexpr int kWholeArmStageW = 12;
inline constexpr int kWholeArmStageG = 21;
inline constexpr double kRateWeightGrowth = 0.02;  // per stage, on c1..c3
// A disk gives kDiskSlackScale eps_k (m): a metre outside a disk costs c4 / kDiskSlackScale.
inline constexpr double kDiskSlackScale = 0.3;

// Throws std::invalid_argument for a horizon below 1 or a non-positive sample time.
Nlp whole_arm_rmpc(const model::RmpcOptions& options);

}  // namespace rmpc::nlp
