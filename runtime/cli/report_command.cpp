// rmpc report: the HTML report of one or more runs of a scenario (the CSV of simulate or
// compare), with the paper's Figs. 3 and 4, the time series and a 3D replay; or of a campaign's
// results (--campaign).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/campaign/result_store.h"
#include "rmpc/campaign/stored_campaign_spec.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/io/output_files.h"
#include "rmpc/report/campaign_report.h"
#include "rmpc/report/html_report.h"
#include "rmpc/report/report_assets.h"
#include "rmpc/report/report_json.h"
#include "rmpc/report/report_run.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_matches.h"
#include "rmpc/sim/scenario.h"
#include "scenario_source.h"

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

// rmpc report --campaign: the results read without writing to them, the spec parsed from its
// stored text and checked against the files on disk.
int campaign_report(const std::filesystem::path& results, const std::filesystem::path& out) {
  const report::ReportAssets assets =
      report::ReportAssets::load(report::ReportAssets::default_dir());
  set_activity(fmt::format("reading the campaign {}", results.string()));
  const campaign::ResultStore store = campaign::ResultStore::read_only(results);
  const campaign::CampaignSpec spec = campaign::stored_campaign_spec(store);
  const std::vector<campaign::RunRecord> records = store.records();
  campaign::check_stored_runs(spec, records, results);
  report::CampaignReportOptions options;
  options.title = fmt::format("rmpc campaign report: {}", spec.name);
  options.store_file = results;
  options.spec_file = store.spec_file();
  options.same_build = store.identity().code_fingerprint == campaign::code_fingerprint();
  if (!options.same_build)
    fmt::print(stderr,
               "rmpc: {} was made by another build of rmpc: its replays may not reproduce the "
               "stored runs exactly\n",
               results.string());
  set_activity(fmt::format("making the report of {} runs", records.size()));
  const std::string json = report::campaign_report_json(spec, records, options);
  io::OutputFiles files;
  files.write(out, report::campaign_html_report(assets, options.title, json));
  files.commit();
  fmt::print("campaign report of {} runs written to {}\n", records.size(), out.string());
  return 0;
}

int report(const Arguments& args) {
  std::filesystem::path out, results;
  ScenarioSource source(ScenarioSource::SeedWithScenario::kRefused);
  bool run_flags = false;  // --run, --dense, --at: a run report's
  std::vector<std::filesystem::path> runs;
  std::vector<std::filesystem::path> dense;  // per run, empty where none
  report::ReportOptions options;
  FlagReader r("report", args);
  while (r.next()) {
    const bool source_flag = source.read(r);
    run_flags = run_flags || source_flag;
    if (source_flag) continue;
    run_flags = run_flags || r.flag() == "--run" || r.flag() == "--dense" || r.flag() == "--at";
    if (r.flag() == "--campaign")
      results = r.value();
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
  if (out.empty()) throw UsageError("--out is required");
  if (!results.empty()) {
    if (run_flags)
      throw UsageError(
          "--campaign makes a campaign's report: give it with --out only (a run's report takes "
          "--scenario or --spec, and --run)");
    check_output("--out", out);
    std::error_code ec;
    if (std::filesystem::equivalent(results, out, ec))
      throw UsageError(fmt::format("--out {} is the results file itself", out.string()));
    return campaign_report(results, out);
  }
  source.check();
  if (runs.empty()) throw UsageError("at least one --run is required");
  check_output("--out", out);

  // Everything is read and checked before the report is written.
  const report::ReportAssets assets =
      report::ReportAssets::load(report::ReportAssets::default_dir());
  set_activity(fmt::format("loading {}", source.describe()));
  const sim::Scenario file_scenario = source.load();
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
  const control::RmpcSettings rmpc_settings = sim::rmpc_settings(sc);  // as rmpc simulate runs
  if (rmpc_settings.budget == control::SolveBudget::kWallClock)
    options.solve_budget_ms = rmpc_settings.solve_budget_ms;
  else
    options.solve_budget_iterations = rmpc_settings.solve_budget_iterations;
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
    "      --dense adds the run before it's continuous trajectory (rmpc validate --dense-csv)\n"
    "  rmpc report --spec FILE --family NAME --seed S --run RUN.csv ... --out FILE\n"
    "      the same, of a campaign's run replayed by rmpc simulate --spec ... --csv RUN.csv\n"
    "  rmpc report --campaign RESULTS.sqlite --out FILE\n"
    "      writes a self-contained HTML report of a campaign's results (read only): its spec,\n"
    "      the statistics per family and controller, the distributions, and every run with\n"
    "      the commands that replay it into a run report\n",
    report};

}  // namespace rmpc::cli
