// rmpc: the closed loop from the command line. Each subcommand is a CliCommand in its own file
// (<name>_command.cpp), listed once in kCommands below.
// Exit codes: 0 done, 1 bad input or failed run, 2 bad command line.
#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <string_view>

#include "cli_command.h"
#include "rmpc/solver/nlp_solver.h"
#include "rmpc/version.h"

namespace rmpc::cli {
extern const CliCommand kSimulateCommand;
extern const CliCommand kCompareCommand;
extern const CliCommand kValidateCommand;
extern const CliCommand kReportCommand;
extern const CliCommand kCampaignCommand;
}  // namespace rmpc::cli

namespace {

using rmpc::cli::CliCommand;

const std::array<const CliCommand*, 5> kCommands = {
    &rmpc::cli::kSimulateCommand, &rmpc::cli::kCompareCommand, &rmpc::cli::kValidateCommand,
    &rmpc::cli::kReportCommand, &rmpc::cli::kCampaignCommand};

std::string usage() {
  std::string text = "usage:\n";
  for (const CliCommand* c : kCommands) text += c->usage;
  text +=
      "\nThe RMPC's solver package is generated for the scenario's arm, compiled and cached on\n"
      "first use (rmpc::builder; $RMPC_CACHE_DIR, else ~/.cache/rmpc).\n"
      "rmpc COMMAND --help shows one command's options and an example; rmpc --version the\n"
      "version and the commit.\n"
      "exit codes: 0 done, 1 bad input or failed run, 2 bad command line\n";
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string_view name = argc > 1 ? argv[1] : "";
  try {
    const rmpc::cli::Arguments args(argv + (argc > 1 ? 2 : 1), argv + argc);
    if (name == "--version") {
      std::fputs("rmpc " RMPC_VERSION " (commit " RMPC_GIT_COMMIT ")\n", stdout);
      return 0;
    }
    const CliCommand* command = nullptr;
    for (const CliCommand* c : kCommands)
      if (c->name == name) command = c;
    bool help = name == "--help" || name == "-h";
    for (std::string_view a : args) help = help || a == "--help" || a == "-h";
    if (help) {
      std::fputs(command ? rmpc::cli::command_help(*command).c_str() : usage().c_str(), stdout);
      return 0;
    }
    if (name.empty()) throw rmpc::cli::UsageError("a command is required");
    if (command == nullptr) throw rmpc::cli::UsageError(fmt::format("unknown command '{}'", name));
    rmpc::solver::retain_freed_heap();
    return command->run(args);
  } catch (const rmpc::cli::UsageError& e) {
    fmt::print(stderr, "rmpc: {}\n\n{}", e.what(), usage());
    return 2;
  } catch (const std::bad_alloc&) {
    // What the command was doing tells which input was too large.
    const std::string& doing = rmpc::cli::activity();
    std::fprintf(stderr, "rmpc %.*s: out of memory%s%s\n", static_cast<int>(name.size()),
                 name.data(), doing.empty() ? "" : " while ", doing.c_str());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rmpc: {}\n", e.what());
    return 1;
  } catch (...) {
    fmt::print(stderr, "rmpc {}: failed with an unknown error\n", name);
    return 1;
  }
}
