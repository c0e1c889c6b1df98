// rmpc compare: the RMPC against the speed-and-separation baseline on one scenario.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "cli_command.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/summary_table.h"
#include "run_scenario.h"

namespace rmpc::cli {
namespace {

int compare(const Arguments& args) {
  std::filesystem::path scenario, csv_dir;
  FlagReader r("compare", args);
  while (r.next()) {
    if (r.flag() == "--scenario")
      scenario = r.value();
    else if (r.flag() == "--csv-dir")
      csv_dir = r.value();
    else
      r.unknown();
  }
  if (scenario.empty()) throw UsageError("--scenario is required");

  const sim::Scenario sc = sim::load_scenario(scenario);
  const sim::RunResult a = run_scenario("rmpc", sc);
  const sim::RunResult b = run_scenario("ssm", sc);
  fmt::print("scenario {}\n", sc.name);
  sim::print_summary_pair(stdout, a.summary, "rmpc", b.summary, "ssm");
  if (a.summary.task_done && b.summary.task_done)
    fmt::print("completion time rmpc/ssm: {:.3f} (the paper: 41.46 s / 68.75 s = 0.603)\n",
               a.summary.completion_time / b.summary.completion_time);
  if (!csv_dir.empty()) {
    std::filesystem::create_directories(csv_dir);
    for (const sim::RunResult* run : {&a, &b}) {
      const std::filesystem::path csv = csv_dir / (run->controller + ".csv");
      sim::write_run_csv(csv, *run);
      sim::write_plan_csv(sim::plan_csv_path(csv), *run);
    }
    fmt::print("time series written to {}\n", csv_dir.string());
  }
  return 0;
}

}  // namespace

extern const CliCommand kCompareCommand{
    "compare",
    "  rmpc compare --scenario FILE [--csv-dir DIR]\n"
    "      runs the RMPC and the speed-and-separation baseline on the scenario, side by side\n",
    compare};

}  // namespace rmpc::cli
