// scenario_with_objects: an example scenario file with its [[objects]] replaced by the test's,
// for tests that need the file's arm, task and settings with objects of their own. The file's
// tables after its first [[objects]] are dropped with them.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "file_text.h"
#include "rmpc/sim/scenario.h"

namespace rmpc_test {

// `file` up to its first [[objects]], then `objects` (TOML text); parsed as `source_name` in the
// file's directory, which its relative paths (the arm file) are read from.
inline rmpc::sim::Scenario scenario_with_objects(const std::filesystem::path& file,
                                                 std::string_view objects,
                                                 std::string_view source_name) {
  std::string text = file_text(file);
  text = text.substr(0, text.find("[[objects]]")) + std::string(objects);
  return rmpc::sim::parse_scenario(text, source_name, file.parent_path());
}

}  // namespace rmpc_test
