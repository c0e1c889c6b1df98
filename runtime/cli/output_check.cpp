#include "output_check.h"

#include <fmt/format.h>

#include <stdexcept>
#include <system_error>

namespace rmpc::cli {

void check_output(std::string_view flag, const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw std::runtime_error(fmt::format("{} {}: is a directory", flag, file.string()));
  const std::filesystem::path dir = file.parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(
        fmt::format("{} {}: the directory {} does not exist", flag, file.string(), dir.string()));
}

void check_output_dir(std::string_view flag, const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(fmt::format("{} {}: is not a directory", flag, dir.string()));
}

}  // namespace rmpc::cli
