// Formulation: which RMPC problem a solver package holds. paper-rmpc is the reference problem
// (docs/reference-problem.md), kept by name and unchanged; whole-arm-rmpc is what the
// closed loop solves (whole_arm_rmpc.h).
#pragma once

#include <string>
#include <string_view>

#include "rmpc/model/rmpc_options.h"
#include "rmpc/nlp/nlp.h"

namespace rmpc::nlp {

enum class Formulation { kPaperRmpc, kWholeArmRmpc };

std::string_view formulation_name(Formulation f);  // "paper-rmpc", "whole-arm-rmpc"
// Throws std::invalid_argument naming the accepted names.
Formulation parse_formulation(std::string_view name);

// The problem f for the options (which the runtime fills from an arm file).
Nlp make_nlp(Formulation f, const model::RmpcOptions& options);

// The default file name and C prefix of a package: package_name(arm, horizon) for paper-rmpc
// (e.g. default_arm_n20), with "_whole" before the horizon for whole-arm-rmpc
// (default_arm_whole_n20).
std::string package_name(Formulation f, const std::string& arm_name, int horizon);

}  // namespace rmpc::nlp
