// rmpc campaign: a Monte-Carlo campaign of scenario families x seeds x controllers on a pool of
// worker threads, its runs stored in SQLite (resumed when started again), its statistics per
// family and controller printed as a table.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/campaign/campaign_pool.h"
#include "rmpc/campaign/campaign_runner.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/campaign_statistics.h"
#include "rmpc/campaign/mpi_campaign.h"
#include "rmpc/campaign/result_store.h"
#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/io/output_files.h"
#include "run_scenario.h"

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

struct CampaignOptions {
  std::filesystem::path spec_file, out, csv;
  std::optional<long> workers;
};

CampaignOptions read_options(const Arguments& args) {
  CampaignOptions o;
  FlagReader r("campaign", args);
  while (r.next()) {
    if (r.flag() == "--spec")
      o.spec_file = r.value();
    else if (r.flag() == "--out")
      o.out = r.value();
    else if (r.flag() == "--workers")
      o.workers = r.integer_in(1, kMaxWorkers);
    else if (r.flag() == "--csv")
      o.csv = r.value();
    else
      r.unknown();
  }
  if (o.spec_file.empty()) throw UsageError("--spec is required");
  if (o.out.empty()) throw UsageError("--out is required");
  return o;
}

// What rank 0 (or the one process) prints and writes once the runs are stored.
void finish(const CampaignOptions& o, const campaign::CampaignSpec& spec,
            const campaign::ResultStore& store, std::size_t ran, double run_s, double all_s,
            const std::string& workers) {
  const std::vector<campaign::RunRecord> records = store.records();
  const std::vector<campaign::FamilyStatistics> stats =
      campaign::campaign_statistics(spec, records);
  campaign::print_campaign_table(stdout, stats);
  fmt::print(
      "runs with collision: of the moving arm; p(coll) <= 95%: the exact (Clopper-Pearson) 95% "
      "upper bound on a run's probability of one; time lost: against the same controller's run "
      "with no objects; struck stopped: runs in which an object walked into the standing arm; "
      "fast objs: runs with an object faster than the base scenario's {:.2f} m/s; least clear: "
      "the least whole-arm clearance (m)\n",
      spec.assumed_max_speed);
  fmt::print("\n");
  campaign::print_causes_table(stdout, stats);
  fmt::print(
      "collisions: runs with a collision of the moving arm / its contact episodes; unavoidable: "
      "contacts no stop could avoid; struck stopped: runs; monitor interv: commands the "
      "safety monitor slowed or replaced by a stop; stops and fallbacks summed by cause; faults "
      "injected and measurements the guard refused; below floor: runs with P3 or P4 below the "
      "workspace floor (z_min); ratio: median completion over the baseline's\n");
  fmt::print("ran {} runs in {:.1f} s ({:.2f} runs/s on {}); {:.1f} s in all\n", ran, run_s,
             run_s > 0 ? static_cast<double>(ran) / run_s : 0.0, workers, all_s);
  if (!o.csv.empty()) {
    io::OutputFiles files;
    files.write(o.csv, campaign::runs_csv(records));
    files.commit();
    fmt::print("{} runs written to {}\n", records.size(), o.csv.string());
  }
}

// Everything a process needs before the runs: the spec, the store (rank 0's) and the runner.
struct CampaignSetup {
  campaign::CampaignSpec spec;
  std::optional<campaign::ResultStore> store;
  std::optional<campaign::CampaignRunner> runner;
};

void set_up(const CampaignOptions& o, bool holds_store, CampaignSetup& s) {
  if (holds_store && !o.csv.empty()) check_output("--csv", o.csv);
  s.spec = campaign::load_campaign_spec(o.spec_file);
  if (holds_store) {
    for (const std::string& w : s.spec.base.warnings) fmt::print(stderr, "{}\n", w);
    s.store.emplace(o.out,
                    campaign::CampaignIdentity{s.spec.name, s.spec.text, s.spec.base_text,
                                               config::arm_fingerprint(s.spec.base.arm),
                                               campaign::code_fingerprint()},
                    o.spec_file);
  }
  s.runner.emplace(s.spec, announced_build_options());
}

void print_plan(const CampaignOptions& o, const CampaignSetup& s, const std::string& workers) {
  const std::size_t total = campaign::campaign_keys(s.spec).size();
  const std::size_t stored = s.store->finished().size();
  fmt::print(
      "campaign '{}' on {}: {} families x {} seeds x {} controllers and {} reference runs with "
      "no objects = {} runs; {} already in {}, {} to run on {}\n",
      s.spec.name, s.spec.base_file.string(), s.spec.families.size(), s.spec.seeds,
      s.spec.controllers.size(), s.spec.controllers.size(), total, stored, o.out.string(),
      total - stored, workers);
  std::fflush(stdout);
}

std::string plural(long n, const char* what) {
  return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
}

long default_workers(int ranks_on_node) {
  const long cores = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
  return std::max(1L, cores / ranks_on_node);
}

int campaign_threads(const CampaignOptions& o) {
  const long workers = o.workers.value_or(default_workers(1));
  const auto t0 = std::chrono::steady_clock::now();
  CampaignSetup s;
  set_up(o, true, s);
  print_plan(o, s, plural(workers, "worker"));
  const auto t_runs = std::chrono::steady_clock::now();
  const std::size_t ran =
      campaign::run_campaign(s.spec, *s.runner, *s.store, static_cast<int>(workers),
                             isatty(fileno(stderr)) ? progress : nullptr);
  const auto t1 = std::chrono::steady_clock::now();
  finish(o, s.spec, *s.store, ran, std::chrono::duration<double>(t1 - t_runs).count(),
         std::chrono::duration<double>(t1 - t0).count(), plural(workers, "worker"));
  return 0;
}

// Under mpirun: the ranks agree that each is set up before any waits for another, and only
// rank 0 prints, stores and writes.
int campaign_ranks(const CampaignOptions& o) {
  const campaign::MpiCampaign mpi;
  const bool root = mpi.rank() == 0;
  const long workers = o.workers.value_or(default_workers(mpi.ranks_on_node()));
  const std::string layout =
      fmt::format("{} x {} per rank", plural(mpi.size(), "MPI rank"), plural(workers, "worker"));
  const auto t0 = std::chrono::steady_clock::now();
  CampaignSetup s;
  std::exception_ptr error;
  try {
    set_up(o, root, s);
  } catch (...) {
    error = std::current_exception();
  }
  if (!mpi.all(error == nullptr)) {
    if (error) std::rethrow_exception(error);
    return 1;  // the rank that failed says why
  }
  if (root) print_plan(o, s, layout);
  const auto t_runs = std::chrono::steady_clock::now();
  const std::size_t ran =
      mpi.run(s.spec, *s.runner, root ? &*s.store : nullptr, static_cast<int>(workers),
              root && isatty(fileno(stderr)) ? progress : nullptr);
  const auto t1 = std::chrono::steady_clock::now();
  if (root)
    finish(o, s.spec, *s.store, ran, std::chrono::duration<double>(t1 - t_runs).count(),
           std::chrono::duration<double>(t1 - t0).count(), layout);
  return 0;
}

int campaign_main(const Arguments& args) {
  const CampaignOptions o = read_options(args);
  return campaign::MpiCampaign::launched() ? campaign_ranks(o) : campaign_threads(o);
}

}  // namespace

extern const CliCommand kCampaignCommand{
    "campaign",
    "  rmpc campaign --spec FILE --out RESULTS.sqlite [--workers K] [--csv FILE]\n"
    "      runs the spec's scenario families x seeds x controllers on K worker threads (default:\n"
    "      the core count), stores every run in RESULTS.sqlite (started again, runs only what\n"
    "      is missing), prints the statistics per family and controller; --csv exports the runs.\n"
    "      Under mpirun -np N (a build with MPI), the runs are shared among the N ranks, K\n"
    "      threads each (default: the cores over the ranks on each machine); rank 0 stores them\n",
    campaign_main};

}  // namespace rmpc::cli
