// rmpc simulate: one scenario, one controller.
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli_command.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/summary_table.h"
#include "run_scenario.h"

namespace rmpc::cli {
namespace {

int simulate(const Arguments& args) {
  std::filesystem::path scenario, csv;
  std::string controller;
  long seed = -1;
  FlagReader r("simulate", args);
  while (r.next()) {
    if (r.flag() == "--scenario")
      scenario = r.value();
    else if (r.flag() == "--controller")
      controller = r.value();
    else if (r.flag() == "--csv")
      csv = r.value();
    else if (r.flag() == "--seed")
      seed = r.integer();
    else
      r.unknown();
  }
  if (scenario.empty()) throw UsageError("--scenario is required");
  if (controller != "rmpc" && controller != "ssm")
    throw UsageError("--controller must be rmpc or ssm");

  if (seed < -1) throw UsageError("--seed must be >= 0");
  sim::Scenario sc = sim::load_scenario(scenario);
  if (seed >= 0) sc = sim::reseeded(sc, static_cast<std::uint64_t>(seed));
  const sim::RunResult run = run_scenario(controller, sc);
  sim::print_summary(stdout, run.summary, run.controller);
  print_invariant_set_check(stdout, sc);
  if (!csv.empty()) {
    sim::write_run_csv(csv, run);
    sim::write_plan_csv(sim::plan_csv_path(csv), run);
    fmt::print("time series written to {} (plans: {})\n", csv.string(),
               sim::plan_csv_path(csv).string());
  }
  return 0;
}

}  // namespace

extern const CliCommand kSimulateCommand{
    "simulate",
    "  rmpc simulate --scenario FILE --controller rmpc|ssm [--seed S] [--csv FILE]\n"
    "      runs one scenario with one controller, prints its summary and writes the time series\n"
    "      (and the plans beside it); --seed draws its random objects and sensor errors anew\n",
    simulate};

}  // namespace rmpc::cli
