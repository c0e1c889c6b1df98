// rmpc campaign: a Monte-Carlo campaign of scenario families x seeds x controllers on a pool of
// worker threads, its runs stored in SQLite (resumed when started again), its statistics per
// family and controller printed as a table.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/campaign/campaign_pool.h"
#include "rmpc/campaign/campaign_runner.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/campaign_statistics.h"
#include "rmpc/campaign/result_store.h"
#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/io/output_files.h"

namespace rmpc::cli {
namespace {

constexpr long kMaxWorkers = 1024;

std::string duration(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  return t >= 60 ? fmt::format("{}m{:02}s", t / 60, t % 60) : fmt::format("{}s", t);
}

// On a terminal only: a line redrawn in place.
void progress(const campaign::CampaignProgress& p) {
  const double rate = p.elapsed_s > 0.0 ? static_cast<double>(p.done) / p.elapsed_s : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(p.to_do - p.done) / rate : NAN;
  fmt::print(stderr, "\r{}/{} runs, {:.1f} runs/s, ETA {}   ", p.done, p.to_do, rate,
             duration(eta));
  if (p.done == p.to_do) fmt::print(stderr, "\n");
}

int campaign_main(const Arguments& args) {
  std::filesystem::path spec_file, out, csv;
  long workers = static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));
  FlagReader r("campaign", args);
  while (r.next()) {
    if (r.flag() == "--spec")
      spec_file = r.value();
    else if (r.flag() == "--out")
      out = r.value();
    else if (r.flag() == "--workers")
      workers = r.integer_in(1, kMaxWorkers);
    else if (r.flag() == "--csv")
      csv = r.value();
    else
      r.unknown();
  }
  if (spec_file.empty()) throw UsageError("--spec is required");
  if (out.empty()) throw UsageError("--out is required");
  if (!csv.empty()) check_output("--csv", csv);

  const auto t0 = std::chrono::steady_clock::now();
  const campaign::CampaignSpec spec = campaign::load_campaign_spec(spec_file);
  for (const std::string& w : spec.base.warnings) fmt::print(stderr, "{}\n", w);
  const campaign::CampaignIdentity identity{spec.name, spec.text, spec.base_text,
                                            config::arm_fingerprint(spec.base.arm),
                                            campaign::code_fingerprint()};
  campaign::ResultStore store(out, identity, spec_file);
  const std::size_t total = campaign::campaign_keys(spec).size();
  const std::size_t stored = store.finished().size();
  fmt::print(
      "campaign '{}' on {}: {} families x {} seeds x {} controllers = {} runs; {} already "
      "in {}, {} to run on {} worker{}\n",
      spec.name, spec.base_file.string(), spec.families.size(), spec.seeds, spec.controllers.size(),
      total, stored, out.string(), total - stored, workers, workers == 1 ? "" : "s");
  std::fflush(stdout);
  const campaign::CampaignRunner runner(spec);
  const auto t_runs = std::chrono::steady_clock::now();
  const std::size_t ran = campaign::run_campaign(spec, runner, store, static_cast<int>(workers),
                                                 isatty(fileno(stderr)) ? progress : nullptr);
  const auto t1 = std::chrono::steady_clock::now();
  const double run_s = std::chrono::duration<double>(t1 - t_runs).count();

  const std::vector<campaign::RunRecord> records = store.records();
  campaign::print_campaign_table(stdout, campaign::campaign_statistics(spec, records));
  fmt::print(
      "runs with collision: of the moving arm; p(coll) <= 95%: the exact (Clopper-Pearson) 95% "
      "upper bound on a run's probability of one; struck stopped: runs in which an object walked "
      "into the standing arm; fast objs: runs with an object faster than the base scenario's "
      "{:.2f} m/s; least clear: the least whole-arm clearance (m)\n",
      spec.assumed_max_speed);
  fmt::print("ran {} runs in {:.1f} s ({:.2f} runs/s on {} worker{}); {:.1f} s in all\n", ran,
             run_s, run_s > 0 ? static_cast<double>(ran) / run_s : 0.0, workers,
             workers == 1 ? "" : "s", std::chrono::duration<double>(t1 - t0).count());
  if (!csv.empty()) {
    io::OutputFiles files;
    files.write(csv, campaign::runs_csv(records));
    files.commit();
    fmt::print("{} runs written to {}\n", records.size(), csv.string());
  }
  return 0;
}

}  // namespace

extern const CliCommand kCampaignCommand{
    "campaign",
    "  rmpc campaign --spec FILE --out RESULTS.sqlite [--workers K] [--csv FILE]\n"
    "      runs the spec's scenario families x seeds x controllers on K worker threads (default:\n"
    "      the core count), stores every run in RESULTS.sqlite (started again, runs only what\n"
    "      is missing), prints the statistics per family and controller; --csv exports the runs\n",
    campaign_main};

}  // namespace rmpc::cli
