// scratch_dir: a fresh, empty folder for a test's files, private to the test process (its pid
// is in the name), so that the tests of several build trees, or two presets, can run at once.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace rmpc_test {

// <tmp>/rmpc_<test>_<pid>/<name>, emptied and created.
inline std::filesystem::path scratch_dir(const std::string& test, const std::string& name = "") {
  std::filesystem::path d = std::filesystem::temp_directory_path() /
                            ("rmpc_" + test + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace rmpc_test
