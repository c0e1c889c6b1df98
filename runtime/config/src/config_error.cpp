#include "rmpc/config/config_error.h"

#include <fmt/format.h>

#include <utility>

namespace rmpc::config {
namespace {

std::string describe(const std::string& file, int line, const std::string& key,
                     const std::string& message) {
  // fmt rather than string concatenation: GCC 12's -Wrestrict misfires on the latter at -O2.
  return fmt::format("{}{}: {}{}", file, line > 0 ? fmt::format(":{}", line) : "",
                     key.empty() ? "" : key + ": ", message);
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(describe(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace rmpc::config
