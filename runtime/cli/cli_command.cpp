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

// One example per command, from the repository's top (its example files), in the order a user
// would meet them: a run, its report, a comparison, a validation, a campaign.
struct CommandExample {
  std::string_view name;
  std::string_view example;
  // Whether the command may run the RMPC, and so build its package; and whether it then says so.
  bool builds_package;
  bool announces_build;
};
constexpr CommandExample kExamples[] = {
    {"simulate",
     "rmpc simulate --scenario examples/scenarios/paper.toml --controller rmpc --csv "
     "out/paper.csv",
     true, true},
    {"report",
     "rmpc report --scenario examples/scenarios/paper.toml --run out/paper.csv --at 12.5 --out "
     "out/paper.html",
     false, false},
    {"compare",
     "rmpc compare --scenario examples/scenarios/random.toml --batch 100 --seed 1 --csv-dir "
     "out/batch",
     true, true},
    {"validate",
     "rmpc validate --scenario examples/scenarios/paper.toml --run out/paper.csv --actuator lag "
     "--tau 0.05",
     true, true},
    {"campaign",
     "rmpc campaign --spec examples/campaigns/default.toml --out out/default.sqlite --workers 2",
     true, false},
};

}  // namespace

std::string command_help(const CliCommand& command) {
  std::string text = fmt::format("usage:\n{}", command.usage);
  for (const CommandExample& e : kExamples) {
    if (e.name != command.name) continue;
    text += fmt::format("\nexample:\n  {}\n\n", e.example);
    if (e.builds_package)
      text += fmt::format(
          "The RMPC's solver package is generated for the scenario's arm, compiled and cached "
          "on\nfirst use ($RMPC_CACHE_DIR, else ~/.cache/rmpc){}.\n",
          e.announces_build ? "; rmpc says when it builds one" : "");
  }
  return text + "exit codes: 0 done, 1 bad input or failed run, 2 bad command line\n";
}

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
