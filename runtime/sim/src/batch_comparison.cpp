#include "rmpc/sim/batch_comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "rmpc/sim/sorted_statistics.h"
#include "rmpc/sim/time_lost.h"

namespace rmpc::sim {
namespace {

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// A figure of either controller, over the batch.
struct Column {
  int done = 0, collisions = 0, with_collision = 0, struck = 0, with_struck = 0, fallbacks = 0;
  int unavoidable = 0, stops = 0, faults = 0, rejected = 0, predictions = 0, interventions = 0;
  long misses = 0;
  int with_miss = 0;
  int stops_at_base = 0, stops_critical = 0, stops_lost = 0, stops_never_valid = 0;
  int fallbacks_failed = 0, fallbacks_over = 0, fallbacks_injected = 0;
  int blocks = 0, ended_blocked = 0, ended_stopped = 0, ran_out = 0;
  double worst_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> completion, stopped, rmpc_time, blocked;
};

Column column(const BatchComparison& b, RunSummary BatchEntry::*which) {
  Column c;
  for (const BatchEntry& e : b.entries) {
    const RunSummary& s = e.*which;
    c.done += s.task_done ? 1 : 0;
    if (s.task_done) c.completion.push_back(s.completion_time);
    c.collisions += s.collisions;
    c.with_collision += s.collisions > 0 ? 1 : 0;
    c.struck += s.struck_while_stopped;
    c.misses += s.prediction_misses;
    c.with_miss += s.prediction_misses > 0 ? 1 : 0;
    c.with_struck += s.struck_while_stopped > 0 ? 1 : 0;
    c.fallbacks += s.fallbacks;
    c.unavoidable += s.unavoidable_contacts;
    c.stops += s.stops;
    c.stops_at_base += s.stops_at_base;
    c.stops_critical += s.stops_critical;
    c.stops_lost += s.stops_object_lost;
    c.stops_never_valid += s.stops_never_valid;
    c.faults += s.faults_injected;
    c.rejected += s.measurements_rejected;
    c.predictions += s.predictions;
    c.interventions += s.monitor_interventions;
    c.fallbacks_failed += s.fallbacks_failed;
    c.fallbacks_over += s.fallbacks_over_time + s.fallbacks_over_iterations;
    c.fallbacks_injected += s.fallbacks_injected;
    c.worst_clearance = std::min(c.worst_clearance, s.min_clearance);
    c.stopped.push_back(s.time_stopped);
    c.rmpc_time.push_back(s.time_rmpc);
    c.blocks += s.blocks;
    c.blocked.push_back(s.time_blocked);
    const RunSummary::Outcome o = s.outcome();
    c.ended_blocked += o == RunSummary::Outcome::kBlocked ? 1 : 0;
    c.ended_stopped += o == RunSummary::Outcome::kStopped ? 1 : 0;
    c.ran_out += o == RunSummary::Outcome::kTimeRanOut ? 1 : 0;
  }
  return c;
}

// The runs' time lost to their objects (s), over the runs done; none without a time with no
// objects.
std::vector<double> time_lost(const Column& c, std::optional<double> no_objects) {
  std::vector<double> lost;
  if (no_objects)
    for (const double t : c.completion) lost.push_back(t - *no_objects);
  return lost;
}

// "12.30 s" for a sample's median or worst; "-" for an empty one.
std::string seconds(std::vector<double>& v, bool worst) {
  if (v.empty()) return "-";
  return fmt::format("{:.2f} s", worst ? *std::max_element(v.begin(), v.end()) : median(v));
}

}  // namespace

void BatchComparison::add(std::uint64_t seed, const RunResult& rmpc, const RunResult& ssm) {
  entries.push_back(BatchEntry{seed, rmpc.summary, ssm.summary});
  for (const Sample& s : rmpc.samples)
    if (s.solved) rmpc_solve_ms.push_back(s.solve_ms);
  for (const RunResult* r : {&rmpc, &ssm}) {
    simulated_time += r->summary.simulated_time;
    wall_time += r->summary.wall_time;
  }
}

namespace {

// Below the table: the completion-time and time-lost ratios, the runs not done and the pace.
// Sorts `ratios` (the completion-time ratios of the scenarios both controllers finished).
void print_ratios(std::FILE* out, const BatchComparison& b, std::vector<double>& ratios) {
  const double worst_ratio = ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end());
  const double mean_ratio = mean(ratios);
  fmt::print(out,
             "completion time rmpc/ssm over {} scenarios done by both: median {:.3f}, mean {:.3f}, "
             "worst {:.3f} (the paper: 0.603)\n",
             ratios.size(), median(ratios), mean_ratio, worst_ratio);
  std::vector<double> lost_ratios;
  if (b.rmpc_no_objects && b.ssm_no_objects)
    for (const BatchEntry& e : b.entries)
      if (e.rmpc.task_done && e.ssm.task_done)
        if (const std::optional<double> q = lost_ratio(e.rmpc.completion_time - *b.rmpc_no_objects,
                                                       e.ssm.completion_time - *b.ssm_no_objects))
          lost_ratios.push_back(*q);
  if (lost_ratios.empty())
    fmt::print(out, "time lost rmpc/ssm: no scenario in which the baseline lost {:g} s or more\n",
               kLostRatioMinimum);
  else
    fmt::print(out,
               "time lost rmpc/ssm over {} scenarios in which the baseline lost {:g} s or more: "
               "median {:.3f}, worst {:.3f} (the target: median at most 0.3)\n",
               lost_ratios.size(), kLostRatioMinimum, median(lost_ratios),
               *std::max_element(lost_ratios.begin(), lost_ratios.end()));
  for (const BatchEntry& e : b.entries)
    for (const auto& [name, run] : {std::pair{"rmpc", &e.rmpc}, std::pair{"ssm", &e.ssm}})
      if (!run->task_done)
        fmt::print(out, "not done: seed {} {}: {}\n", e.seed, name, run->unfinished);
  fmt::print(out, "simulated {:.0f} s in {:.1f} s: {:.1f}x real time\n", b.simulated_time,
             b.wall_time, b.wall_time > 0 ? b.simulated_time / b.wall_time : 0.0);
}

}  // namespace

void print_batch_table(std::FILE* out, const BatchComparison& b) {
  Column r = column(b, &BatchEntry::rmpc), s = column(b, &BatchEntry::ssm);
  std::vector<double> ratios;
  for (const BatchEntry& e : b.entries)
    if (e.rmpc.task_done && e.ssm.task_done)
      ratios.push_back(e.rmpc.completion_time / e.ssm.completion_time);
  std::vector<double> solves = b.rmpc_solve_ms;

  const auto n = b.entries.size();
  fmt::print(out, "batch of {} scenarios from '{}'\n", n, b.scenario);
  const auto row = [&](std::string_view figure, const std::string& a, const std::string& c) {
    fmt::print(out, "{:<42}{:>18}{:>18}\n", figure, a, c);
  };
  row("", "rmpc", "ssm");
  row("tasks done", fmt::format("{}/{}", r.done, n), fmt::format("{}/{}", s.done, n));
  const auto ended = [](const Column& c) {
    return fmt::format("{} / {} / {}", c.ended_blocked, c.ended_stopped, c.ran_out);
  };
  row("  not done: blocked / stopped / ran out", ended(r), ended(s));
  const double r_mean = mean(r.completion), s_mean = mean(s.completion);
  row("completion time median", fmt::format("{:.2f} s", median(r.completion)),
      fmt::format("{:.2f} s", median(s.completion)));
  row("completion time mean", fmt::format("{:.2f} s", r_mean), fmt::format("{:.2f} s", s_mean));
  const auto alone = [](std::optional<double> t) {
    return t ? fmt::format("{:.2f} s", *t) : std::string("not done");
  };
  row("completion time with no objects", alone(b.rmpc_no_objects), alone(b.ssm_no_objects));
  std::vector<double> r_lost = time_lost(r, b.rmpc_no_objects);
  std::vector<double> s_lost = time_lost(s, b.ssm_no_objects);
  row("time lost to the objects median", seconds(r_lost, false), seconds(s_lost, false));
  row("time lost to the objects worst", seconds(r_lost, true), seconds(s_lost, true));
  row("collisions (arm moving)", fmt::format("{} in {}", r.collisions, r.with_collision),
      fmt::format("{} in {}", s.collisions, s.with_collision));
  row("struck while stopped", fmt::format("{} in {}", r.struck, r.with_struck),
      fmt::format("{} in {}", s.struck, s.with_struck));
  row("prediction misses", fmt::format("{} in {}", r.misses, r.with_miss),
      fmt::format("{} in {}", s.misses, s.with_miss));
  row("worst min whole-arm clearance", fmt::format("{:.3f} m", r.worst_clearance),
      fmt::format("{:.3f} m", s.worst_clearance));
  row("time stopped mean", fmt::format("{:.2f} s", mean(r.stopped)),
      fmt::format("{:.2f} s", mean(s.stopped)));
  row("time blocked mean", fmt::format("{:.2f} s ({})", mean(r.blocked), r.blocks),
      fmt::format("{:.2f} s ({})", mean(s.blocked), s.blocks));
  row("time in RMPC mode mean", fmt::format("{:.2f} s", mean(r.rmpc_time)), "");
  const double solve_median = median(solves), solve_p99 = nearest_rank(solves, 0.99);
  row("solves", fmt::format("{}", solves.size()), "");
  row("solve time median (pooled)", fmt::format("{:.3f} ms", solve_median), "");
  row("solve time p99 (pooled)", fmt::format("{:.3f} ms", solve_p99), "");
  row("solve time max", fmt::format("{:.3f} ms", solves.empty() ? 0.0 : solves.back()), "");
  row("fallbacks", fmt::format("{}", r.fallbacks), fmt::format("{}", s.fallbacks));
  row("  solve failed / over budget / injected",
      fmt::format("{} / {} / {}", r.fallbacks_failed, r.fallbacks_over, r.fallbacks_injected), "");
  row("unavoidable contacts", fmt::format("{}", r.unavoidable), fmt::format("{}", s.unavoidable));
  row("stops", fmt::format("{}", r.stops), fmt::format("{}", s.stops));
  const auto causes = [](const Column& c) {
    return fmt::format("{} / {} / {} / {}", c.stops_at_base, c.stops_critical, c.stops_lost,
                       c.stops_never_valid);
  };
  row("  at base / critical / lost / never valid", causes(r), causes(s));
  row("faults injected", fmt::format("{}", r.faults), fmt::format("{}", s.faults));
  row("measurements rejected", fmt::format("{}", r.rejected), fmt::format("{}", s.rejected));
  row("objects predicted (object-samples)", fmt::format("{}", r.predictions),
      fmt::format("{}", s.predictions));
  row("monitor interventions", fmt::format("{}", r.interventions),
      fmt::format("{}", s.interventions));
  print_ratios(out, b, ratios);
}

void write_batch_csv(const std::filesystem::path& path, const BatchComparison& b) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot open for writing", path.string()));
  out << "seed";
  for (const char* c : {"rmpc", "ssm"})
    out << fmt::format(
        ",{0}_done,{0}_completion_time,{0}_min_clearance,{0}_collisions,"
        "{0}_struck_while_stopped,{0}_time_stopped",
        c);
  out << ",ratio\n";
  for (const BatchEntry& e : b.entries) {
    out << e.seed;
    for (const RunSummary* s : {&e.rmpc, &e.ssm})
      out << fmt::format(",{:d},{},{},{},{},{}", s->task_done, s->completion_time, s->min_clearance,
                         s->collisions, s->struck_while_stopped, s->time_stopped);
    out << fmt::format(",{}\n", e.rmpc.completion_time / e.ssm.completion_time);
  }
  out.close();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the file", path.string()));
}

}  // namespace rmpc::sim
