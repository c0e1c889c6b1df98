#include "rmpc/control/phase.h"

namespace rmpc::control {

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::kApproach:
      return "approach";
    case Phase::kDescend:
      return "descend";
    case Phase::kPick:
      return "pick";
    case Phase::kLift:
      return "lift";
    case Phase::kTransfer:
      return "transfer";
    case Phase::kPlace:
      return "place";
    case Phase::kReturn:
      return "return";
  }
  return "unknown";
}

}  // namespace rmpc::control
