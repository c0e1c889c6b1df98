// rmpc compare: the RMPC against the speed-and-separation baseline, on one scenario or on a
// seeded batch of its random variants.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/io/output_files.h"
#include "rmpc/sim/batch_comparison.h"
#include "rmpc/sim/plan_csv.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "rmpc/sim/summary_table.h"
#include "run_scenario.h"

namespace rmpc::cli {
namespace {

// On a terminal a bar redrawn in place; in a log a line every tenth of the batch.
void progress(std::size_t done, std::size_t total) {
  if (isatty(fileno(stderr))) {
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(kWidth * done / total);
    fmt::print(stderr, "\r[{:#<{}}{:-<{}}] {}/{} scenarios", "", filled, "", kWidth - filled, done,
               total);
    if (done == total) fmt::print(stderr, "\n");
  } else if (done == total || (done * 10 / total) != ((done - 1) * 10 / total)) {
    fmt::print(stderr, "{}/{} scenarios\n", done, total);
  }
}

// Every run's time series and plans, all or none.
void write_runs(const std::filesystem::path& csv_dir, const sim::RunResult& a,
                const sim::RunResult& b) {
  set_activity(fmt::format("writing the runs to {}", csv_dir.string()));
  io::OutputFiles out;
  out.create_directories(csv_dir);
  for (const sim::RunResult* run : {&a, &b}) {
    const std::filesystem::path csv = csv_dir / (run->controller + ".csv");
    out.write_with(csv, [&](const std::filesystem::path& tmp) { sim::write_run_csv(tmp, *run); });
    out.write_with(sim::plan_csv_path(csv),
                   [&](const std::filesystem::path& tmp) { sim::write_plan_csv(tmp, *run); });
    out.write_with(sim::events_csv_path(csv),
                   [&](const std::filesystem::path& tmp) { sim::write_events_csv(tmp, *run); });
  }
  out.commit();
}

int compare_one(const sim::Scenario& sc, const std::filesystem::path& csv_dir) {
  set_activity(fmt::format("running {} with rmpc", sc.name));
  const sim::RunResult a = run_scenario("rmpc", sc);
  set_activity(fmt::format("running {} with ssm", sc.name));
  const sim::RunResult b = run_scenario("ssm", sc);
  set_activity(fmt::format("running {} with no objects", sc.name));
  const std::optional<double> a_alone = no_object_time("rmpc", sc);
  const std::optional<double> b_alone = no_object_time("ssm", sc);
  fmt::print("scenario {}\n", sc.name);
  sim::print_summary_pair(stdout, a.summary, "rmpc", b.summary, "ssm");
  print_invariant_set_check(stdout, sc);
  if (a.summary.task_done && b.summary.task_done)
    fmt::print("completion time rmpc/ssm: {:.3f} (the paper: 41.46 s / 68.75 s = 0.603)\n",
               a.summary.completion_time / b.summary.completion_time);
  print_time_lost_pair(stdout, a.summary, a_alone, b.summary, b_alone);
  if (!csv_dir.empty()) {
    write_runs(csv_dir, a, b);
    fmt::print("time series written to {}\n", csv_dir.string());
  }
  return 0;
}

int compare_batch(const std::filesystem::path& file, const sim::Scenario& sc, long count,
                  std::uint64_t first_seed, const std::filesystem::path& csv_dir) {
  if (sc.random.count == 0)
    throw std::runtime_error(fmt::format(
        "{}: random.count is 0: --batch draws the random objects anew, and there are none",
        file.string()));
  const auto total = static_cast<std::size_t>(count);
  const std::uint64_t last_first = std::numeric_limits<std::uint64_t>::max() - (total - 1);
  if (first_seed > last_first)
    throw UsageError(fmt::format(
        "seed {} with --batch {}: the seeds would pass 2^64 - 1; give --seed in [0, {}]",
        first_seed, count, last_first));
  sim::BatchComparison batch;
  batch.scenario = sc.name;
  // Once for the batch: with no objects the seed changes nothing (sim::without_objects).
  set_activity(fmt::format("running {} with no objects", sc.name));
  batch.rmpc_no_objects = no_object_time("rmpc", sc);
  batch.ssm_no_objects = no_object_time("ssm", sc);
  for (std::size_t i = 0; i < total; ++i) {
    const std::uint64_t seed = first_seed + i;
    set_activity(fmt::format("running {} with seed {}", sc.name, seed));
    const sim::Scenario variant = sim::reseeded(sc, seed);
    batch.add(seed, run_scenario("rmpc", variant), run_scenario("ssm", variant));
    progress(i + 1, total);
  }
  fmt::print("seeds {} to {}\n", first_seed, first_seed + (total - 1));
  sim::print_batch_table(stdout, batch);
  if (!csv_dir.empty()) {
    const std::filesystem::path csv = csv_dir / "batch.csv";
    set_activity(fmt::format("writing {}", csv.string()));
    io::OutputFiles out;
    out.create_directories(csv_dir);
    out.write_with(csv,
                   [&](const std::filesystem::path& tmp) { sim::write_batch_csv(tmp, batch); });
    out.commit();
    fmt::print("per-scenario figures written to {}\n", csv.string());
  }
  return 0;
}

int compare(const Arguments& args) {
  std::filesystem::path scenario, csv_dir;
  std::optional<long> batch;
  std::optional<std::uint64_t> seed;
  FlagReader r("compare", args);
  while (r.next()) {
    if (r.flag() == "--scenario")
      scenario = r.value();
    else if (r.flag() == "--csv-dir")
      csv_dir = r.value();
    else if (r.flag() == "--batch")
      batch = r.integer_in(1, config::limits::kMaxBatch);
    else if (r.flag() == "--seed")
      seed = r.unsigned_integer();
    else
      r.unknown();
  }
  if (scenario.empty()) throw UsageError("--scenario is required");
  if (seed && !batch) throw UsageError("--seed needs --batch");
  if (!csv_dir.empty()) check_output_dir("--csv-dir", csv_dir);

  set_activity(fmt::format("loading the scenario {}", scenario.string()));
  const sim::Scenario sc = sim::load_scenario(scenario);
  if (!batch) return compare_one(sc, csv_dir);
  return compare_batch(scenario, sc, *batch, seed.value_or(sc.random.seed), csv_dir);
}

}  // namespace

extern const CliCommand kCompareCommand{
    "compare",
    "  rmpc compare --scenario FILE [--csv-dir DIR]\n"
    "      runs the RMPC and the speed-and-separation baseline on the scenario, side by side,\n"
    "      with the time each lost to the objects (against the scenario with none) and the\n"
    "      ratio of the two, and writes DIR/rmpc.csv, DIR/ssm.csv and their plans\n"
    "  rmpc compare --scenario FILE --batch K [--seed S] [--csv-dir DIR]\n"
    "      the same over K variants (K in [1, 100000]) of the scenario, its random objects and\n"
    "      sensor errors drawn from seeds S, S+1, ... (S in [0, 2^64 - K]; default: the\n"
    "      scenario's [random] seed); prints the paired table (the time lost and its ratio\n"
    "      median over the scenarios where the baseline lost at least 5 s among it) and\n"
    "      writes DIR/batch.csv\n"
    "      (the files of a compare are written all or none)\n",
    compare};

}  // namespace rmpc::cli
