// CliCommand: one subcommand of the `rmpc` program. Each command lives in its own translation
// unit (<name>_command.cpp) and is listed once in rmpc.cpp's table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/config/plausible_range.h"

namespace rmpc::cli {

// A bad command line: rmpc prints the message and the usage, and exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A command's arguments after its name, e.g. {"--scenario", "paper.toml"}.
using Arguments = std::vector<std::string_view>;

struct CliCommand {
  std::string_view name;
  std::string_view usage;  // its lines of the program's usage text
  // Returns the exit code (0 done, 1 failed); throws UsageError on a bad command line and any
  // std::exception on failure (printed as "rmpc: <what>", exit code 1).
  int (*run)(const Arguments& args);
};

// `rmpc <name> --help`: the command's usage lines (its options, their defaults and ranges), an
// example, and the exit codes.
std::string command_help(const CliCommand& command);

// What the running command is doing, for rmpc's message when memory runs out ("rmpc simulate:
// out of memory while running paper with rmpc"); each command names the steps that
// may need much memory before it starts them.
void set_activity(std::string what);
const std::string& activity();

// Walks a command's flags: "--flag value" pairs and bare "--switch"es.
//   FlagReader r("simulate", args);
//   while (r.next()) if (r.flag() == "--csv") csv = r.value(); else r.unknown();
class FlagReader {
 public:
  FlagReader(std::string_view command, const Arguments& args) : command_(command), args_(args) {}

  bool next() { return ++i_ < args_.size(); }
  std::string_view flag() const { return args_[i_]; }
  std::string value();  // the argument after the flag, which it consumes
  double number();      // value() as a finite number
  long integer();       // value() as an integer
  // value() as a number within range, or an integer within [least, most]; the message names the
  // flag and the range.
  double number_in(const config::PlausibleRange& range);
  long integer_in(long least, long most);
  // value() as an unsigned 64-bit integer (a seed): a sign, even "-0", is refused.
  std::uint64_t unsigned_integer();
  [[noreturn]] void unknown() const;  // "unknown argument '--x' for simulate"

 private:
  std::string_view command_;
  const Arguments& args_;
  std::size_t i_ = static_cast<std::size_t>(-1);
};

}  // namespace rmpc::cli
