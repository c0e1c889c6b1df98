#include "rmpc/nlp/formulation.h"

#include <stdexcept>

#include "rmpc/nlp/package_source.h"
#include "rmpc/nlp/paper_rmpc.h"
#include "rmpc/nlp/whole_arm_rmpc.h"

namespace rmpc::nlp {

std::string_view formulation_name(Formulation f) {
  return f == Formulation::kPaperRmpc ? "paper-rmpc" : "whole-arm-rmpc";
}

Formulation parse_formulation(std::string_view name) {
  for (Formulation f : {Formulation::kPaperRmpc, Formulation::kWholeArmRmpc})
    if (name == formulation_name(f)) return f;
  throw std::invalid_argument("unknown formulation '" + std::string(name) +
                              "' (paper-rmpc or whole-arm-rmpc)");
}

Nlp make_nlp(Formulation f, const model::RmpcOptions& options) {
  return f == Formulation::kPaperRmpc ? paper_rmpc(options) : whole_arm_rmpc(options);
}

std::string package_name(Formulation f, const std::string& arm_name, int horizon) {
  return f == Formulation::kPaperRmpc ? package_name(arm_name, horizon)
                                      : package_name(arm_name + "_whole", horizon);
}

}  // namespace rmpc::nlp
