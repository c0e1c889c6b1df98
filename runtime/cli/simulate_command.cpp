// rmpc simulate: one scenario, one controller.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/io/output_files.h"
#include "rmpc/sim/plan_csv.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "rmpc/sim/summary_table.h"
#include "run_scenario.h"
#include "scenario_source.h"

namespace rmpc::cli {
namespace {

// The run, its plans and its events, all or none.
void write_run(const std::filesystem::path& csv, const sim::RunResult& run) {
  set_activity(fmt::format("writing {}", csv.string()));
  io::OutputFiles out;
  out.write_with(csv, [&](const std::filesystem::path& tmp) { sim::write_run_csv(tmp, run); });
  out.write_with(sim::plan_csv_path(csv),
                 [&](const std::filesystem::path& tmp) { sim::write_plan_csv(tmp, run); });
  out.write_with(sim::events_csv_path(csv),
                 [&](const std::filesystem::path& tmp) { sim::write_events_csv(tmp, run); });
  out.commit();
}

int simulate(const Arguments& args) {
  std::filesystem::path csv;
  std::string controller;
  ScenarioSource source(ScenarioSource::SeedWithScenario::kReseeds);
  FlagReader r("simulate", args);
  while (r.next()) {
    if (source.read(r)) continue;
    if (r.flag() == "--controller")
      controller = r.value();
    else if (r.flag() == "--csv")
      csv = r.value();
    else
      r.unknown();
  }
  source.check();
  const std::string_view runs = campaign::base_controller(controller);
  if (runs != "rmpc" && runs != "ssm")
    throw UsageError("--controller must be rmpc or ssm (rmpc+monitor, ssm+monitor with --spec)");
  if (!csv.empty()) {
    check_output("--csv", csv);
    check_output("--csv", sim::plan_csv_path(csv));
    check_output("--csv", sim::events_csv_path(csv));
  }

  set_activity(fmt::format("loading {}", source.describe()));
  const sim::Scenario sc = source.load(controller);
  set_activity(fmt::format("running {} with {}", sc.name, controller));
  const sim::RunResult run = run_scenario(runs, sc);
  sim::print_summary(stdout, run.summary, run.controller);
  set_activity(fmt::format("running {} with {} and no objects", sc.name, controller));
  print_time_lost(stdout, run.summary, no_object_time(runs, sc));
  print_invariant_set_check(stdout, sc);
  if (!csv.empty()) {
    write_run(csv, run);
    fmt::print("time series written to {} (plans: {}, fault events: {})\n", csv.string(),
               sim::plan_csv_path(csv).string(), sim::events_csv_path(csv).string());
  }
  return 0;
}

}  // namespace

extern const CliCommand kSimulateCommand{
    "simulate",
    "  rmpc simulate --scenario FILE --controller rmpc|ssm [--seed S] [--csv FILE]\n"
    "  rmpc simulate --spec FILE --family NAME --seed S --controller C [--csv FILE]\n"
    "      runs one scenario with one controller, prints its summary, the task's time with the\n"
    "      scenario's objects removed and the time lost to them, and writes the time series\n"
    "      (and the plans and fault events beside it, all or none); --seed S in [0, 2^64 - 1]\n"
    "      draws its random objects and sensor errors anew; --spec, --family and --seed replay\n"
    "      one run of a campaign (rmpc campaign), the same scenario as the campaign ran, bit for\n"
    "      bit; C is rmpc or ssm, or one of the campaign's rmpc+monitor, ssm+monitor\n",
    simulate};

}  // namespace rmpc::cli
