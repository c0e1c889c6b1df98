// Fixtures of the control tests: the default arm of the reference problem and a pick-and-place
// task it can do. The including test defines RMPC_SOURCE_DIR.
#pragma once

#include <filesystem>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/pick_and_place_task.h"

namespace rmpc::testing {

inline const config::ArmConfig& default_arm() {
  static const config::ArmConfig arm = config::load_arm_config(
      std::filesystem::path(RMPC_SOURCE_DIR) / "examples" / "arms" / "default-arm.toml");
  return arm;
}

// Pick and place at radius 3.6 and 3.5 m, low; two cycles.
inline control::PickAndPlaceTask test_task() {
  control::PickAndPlaceTask t;
  t.home = {3.5, 0.0, 1.5};
  t.pick = {0.0, 3.6, 0.5};
  t.place = {2.5, -2.5, 0.5};
  t.approach_height = 1.0;
  t.dwell = 0.5;
  t.cycles = 2;
  return t;
}

}  // namespace rmpc::testing
