#include "cli_command.h"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <system_error>
#include <utility>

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

namespace {

std::string& current_activity() {
  static std::string what;
  return what;
}

// The integer in text, or nothing when it is not one (or does not fit a long).
std::optional<long> parse_long(const std::string& text) {
  long v = 0;
  const char* end = text.data() + text.size();
  const auto [at, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || at != end) return std::nullopt;
  return v;
}

}  // namespace

void set_activity(std::string what) {
  current_activity() = std::move(what);
}
const std::string& activity() {
  return current_activity();
}

long FlagReader::integer() {
  const std::string_view name = flag();
  const std::string text = value();
  const std::optional<long> v = parse_long(text);
  if (!v) throw UsageError(fmt::format("{} needs an integer, got '{}'", name, text));
  return *v;
}

double FlagReader::number_in(const config::PlausibleRange& range) {
  const std::string_view name = flag();
  const double v = number();
  if (!range.contains(v))
    throw UsageError(
        fmt::format("{} {} is outside the allowed range {}", name, v, range.describe()));
  return v;
}

long FlagReader::integer_in(long least, long most) {
  const std::string_view name = flag();
  const std::string text = value();
  const std::optional<long> v = parse_long(text);
  if (!v)
    throw UsageError(
        fmt::format("{} needs an integer in [{}, {}], got '{}'", name, least, most, text));
  if (*v < least || *v > most)
    throw UsageError(
        fmt::format("{} {} is outside the allowed range [{}, {}]", name, *v, least, most));
  return *v;
}

std::uint64_t FlagReader::unsigned_integer() {
  const std::string_view name = flag();
  const std::string text = value();
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [at, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || at != end)
    throw UsageError(fmt::format("{} needs an integer in [0, {}], got '{}'", name,
                                 std::numeric_limits<std::uint64_t>::max(), text));
  return v;
}

void FlagReader::unknown() const {
  throw UsageError(fmt::format("unknown argument '{}' for {}", flag(), command_));
}

}  // namespace rmpc::cli
