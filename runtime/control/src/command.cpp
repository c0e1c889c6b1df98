#include "rmpc/control/command.h"

namespace rmpc::control {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kNominal:
      return "nominal";
    case Mode::kRmpc:
      return "rmpc";
    case Mode::kRejoin:
      return "rejoin";
    case Mode::kSlowed:
      return "slowed";
    case Mode::kStopped:
      return "stopped";
  }
  return "unknown";
}

}  // namespace rmpc::control
