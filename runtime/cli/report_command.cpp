// rmpc report: the HTML report of one or more runs of a scenario (the CSV of simulate or
// compare), with the paper's Figs. 3 and 4, the time series and a 3D replay.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/io/output_files.h"
#include "rmpc/report/html_report.h"
#include "rmpc/report/report_assets.h"
#include "rmpc/report/report_json.h"
#include "rmpc/report/report_run.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::cli {
namespace {

// Each --at within the longest run: an instant after its end would show its last sample.
void check_instants(const std::vector<double>& instants,
                    const std::vector<std::filesystem::path>& files,
                    const std::vector<report::ReportRun>& runs) {
  std::size_t longest = 0;
  auto length = [&](std::size_t i) {
    return runs[i].run.samples.empty() ? 0.0 : runs[i].run.samples.back().t;
  };
  for (std::size_t i = 1; i < runs.size(); ++i)
    if (length(i) > length(longest)) longest = i;
  for (double t : instants)
    if (t > length(longest))
      throw UsageError(fmt::format("--at {:g} is outside the run's length [0, {:g}] s of {}", t,
                                   length(longest), files[longest].string()));
}

int report(const Arguments& args) {
  std::filesystem::path scenario, out;
  std::vector<std::filesystem::path> runs;
  std::vector<std::filesystem::path> dense;  // per run, empty where none
  report::ReportOptions options;
  FlagReader r("report", args);
  while (r.next()) {
    if (r.flag() == "--scenario")
      scenario = r.value();
    else if (r.flag() == "--run") {
      runs.emplace_back(r.value());
      dense.emplace_back();
    } else if (r.flag() == "--dense") {
      if (runs.empty()) throw UsageError("--dense follows the --run it belongs to");
      dense.back() = r.value();
    } else if (r.flag() == "--at")
      options.instants.push_back(r.number_in(config::limits::kDuration));
    else if (r.flag() == "--out")
      out = r.value();
    else
      r.unknown();
  }
  if (scenario.empty()) throw UsageError("--scenario is required");
  if (runs.empty()) throw UsageError("at least one --run is required");
  if (out.empty()) throw UsageError("--out is required");
  check_output("--out", out);

  // Everything is read and checked before the report is written.
  const report::ReportAssets assets =
      report::ReportAssets::load(report::ReportAssets::default_dir());
  const sim::Scenario file_scenario = sim::load_scenario(scenario);
  std::vector<report::ReportRun> loaded;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    set_activity(fmt::format("reading the run {}", runs[i].string()));
    loaded.push_back(report::load_report_run(runs[i], file_scenario));
    if (!dense[i].empty()) report::load_dense_trajectory(dense[i], loaded.back());
    if (loaded.back().run.seed != loaded.front().run.seed)
      throw std::runtime_error(fmt::format(
          "{}: its objects were drawn with another seed than {}'s: a report shows one scenario",
          runs[i].string(), runs[0].string()));
  }
  check_instants(options.instants, runs, loaded);
  // The objects the runs met (drawn again from their seed, for runs of rmpc simulate --seed).
  const sim::Scenario sc = sim::scenario_of_run(file_scenario, loaded.front().run);
  options.title = fmt::format("rmpc report: {}", sc.name);
  const control::RmpcSettings rmpc_settings;  // the settings rmpc simulate runs with
  options.solve_budget_ms = rmpc_settings.solve_budget_ms;
  options.footprint_margin = rmpc_settings.margin;
  set_activity(fmt::format("making the report of {} runs", loaded.size()));
  const std::string json = report::report_json(sc, loaded, options);
  io::OutputFiles files;
  files.write(out, report::html_report(assets, options.title, json));
  files.commit();
  fmt::print("report written to {}\n", out.string());
  return 0;
}

}  // namespace

extern const CliCommand kReportCommand{
    "report",
    "  rmpc report --scenario FILE --run RUN.csv [--dense DENSE.csv] [--run ...] [--at T ...]\n"
    "              --out FILE\n"
    "      writes a self-contained HTML report of the runs (made with this scenario): Figs. 3\n"
    "      and 4 of the paper, clearance, modes, joints, solve times, summary, a 3D replay;\n"
    "      --at sets the instants (s, within the runs' length) of the side and top views\n"
    "      (default: closest approaches);\n"
    "      --dense adds the run before it's continuous trajectory (rmpc validate --dense-csv)\n",
    report};

}  // namespace rmpc::cli
