#include "cli_command.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace rmpc::cli {

std::string FlagReader::value() {
  if (i_ + 1 >= args_.size()) throw UsageError(fmt::format("{} needs a value", flag()));
  return std::string(args_[++i_]);
}

double FlagReader::number() {
  const std::string_view name = flag();
  const std::string text = value();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    throw UsageError(fmt::format("{} needs a number, got '{}'", name, text));
  return v;
}

long FlagReader::integer() {
  const std::string_view name = flag();
  const std::string text = value();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0)
    throw UsageError(fmt::format("{} needs an integer, got '{}'", name, text));
  return v;
}

double FlagReader::number_in(const config::PlausibleRange& range) {
  const std::string_view name = flag();
  const double v = number();
  if (!range.contains(v))
    throw UsageError(fmt::format("{} {} is outside the allowed range {}", name, v,
                                 range.describe()));
  return v;
}

long FlagReader::integer_in(long least, long most) {
  const std::string_view name = flag();
  const long v = integer();
  if (v < least || v > most)
    throw UsageError(fmt::format("{} {} is outside the allowed range [{}, {}]", name, v, least,
                                 most));
  return v;
}

void FlagReader::unknown() const {
  throw UsageError(fmt::format("unknown argument '{}' for {}", flag(), command_));
}

}  // namespace rmpc::cli
