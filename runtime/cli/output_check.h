// check_output: an output path given on the command line, checked before the work that makes its
// content (a closed-loop run may take minutes), so that a typo does not throw the work away.
// Writing itself stays all or nothing (io::OutputFiles).
#pragma once

#include <filesystem>
#include <string_view>

namespace rmpc::cli {

// Throws std::runtime_error naming the flag and the path when the path is a directory or its
// directory does not exist.
void check_output(std::string_view flag, const std::filesystem::path& file);
// Throws when dir exists and is not a directory (it is created when missing).
void check_output_dir(std::string_view flag, const std::filesystem::path& dir);

}  // namespace rmpc::cli
