// arm_fingerprint: a short digest of every number and name of an ArmConfig, so that files made
// for one arm (a run's time series, a generated package) can be checked against the arm they are
// used with. Two configs have the same fingerprint exactly when they read back the same.
#pragma once

#include <string>

#include "rmpc/config/arm_config.h"

namespace rmpc::config {

// 16 lowercase hex digits (FNV-1a, 64 bits, over the config's values in their shortest exact
// decimal form).
std::string arm_fingerprint(const ArmConfig& arm);

}  // namespace rmpc::config
