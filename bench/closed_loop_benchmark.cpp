// closed_loop_benchmark: the RMPC's solves in the closed loop, as rmpc simulate makes them (the
// solver package built or loaded from the cache for the scenario's arm): wall and thread-CPU
// milliseconds and Ipopt iterations per solve, median, p99 (nearest rank) and max, on the paper's
// case and on a seeded batch of random.toml, in one run, beside the targets (median <= 0.5 ms,
// p99 <= 3 ms), the solves that decide the command apart from the background solves and with them.
// On a loaded machine the wall times include the time the solve waited for a core;
// the CPU times and the iterations do not.
//
// Usage: closed_loop_benchmark [SEEDS]   (default 20 seeds of random.toml, from seed 1)
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "rmpc/builder/package_builder.h"
#include "rmpc/campaign/closed_loop_run.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/sorted_statistics.h"

namespace {

struct Solves {
  std::vector<double> ms, cpu_ms;
  std::vector<double> iterations;
  void add(double wall, double cpu, int its) {
    ms.push_back(wall);
    cpu_ms.push_back(cpu);
    iterations.push_back(its);
  }
};

// A batch's solves: those that decided the command, the background solves that kept a takeover's
// warm start recent (RmpcSettings::background_solves), and both.
struct Runs {
  Solves command, background, all;
  int runs = 0, collisions = 0, fallbacks = 0;
};

void add_run(const rmpc::sim::Scenario& sc, const rmpc::solver::SolverPackage& package, Runs& out) {
  const rmpc::sim::RunResult r = rmpc::campaign::closed_loop_run("rmpc", sc, &package);
  for (const auto& s : r.samples) {
    if (s.solved) {
      out.command.add(s.solve_ms, s.solve_cpu_ms, s.iterations);
      out.all.add(s.solve_ms, s.solve_cpu_ms, s.iterations);
    }
    if (s.background.solved) {
      out.background.add(s.background.ms, s.background.cpu_ms, s.background.iterations);
      out.all.add(s.background.ms, s.background.cpu_ms, s.background.iterations);
    }
  }
  ++out.runs;
  out.collisions += r.summary.collisions;
  out.fallbacks += r.summary.fallbacks;
}

// "median / p99 / max", each time marked where it misses its target.
std::string times(std::vector<double> v) {
  using rmpc::sim::median;
  using rmpc::sim::nearest_rank;
  std::sort(v.begin(), v.end());
  const double med = median(v), p99 = nearest_rank(v, 0.99);
  return fmt::format("{:.2f}{} / {:.2f}{} / {:.2f}", med, med <= 0.5 ? "" : " (over)", p99,
                     p99 <= 3.0 ? "" : " (over)", v.back());
}

void print_row(const std::string& name, const char* solves, Solves s, const Runs& r) {
  using rmpc::sim::median;
  using rmpc::sim::nearest_rank;
  if (s.ms.empty()) {
    fmt::print("| {} | {} | {} | 0 | - | - | - | {} | {} |\n", name, solves, r.runs, r.collisions,
               r.fallbacks);
    return;
  }
  std::sort(s.iterations.begin(), s.iterations.end());
  fmt::print("| {} | {} | {} | {} | {} | {} | {:.0f} / {:.0f} / {:.0f} | {} | {} |\n", name, solves,
             r.runs, s.ms.size(), times(s.ms), times(s.cpu_ms), median(s.iterations),
             nearest_rank(s.iterations, 0.99), s.iterations.back(), r.collisions, r.fallbacks);
}

void print_rows(const std::string& name, const Runs& r) {
  print_row(name, "command", r.command, r);
  print_row(name, "background", r.background, r);
  print_row(name, "all", r.all, r);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  const auto paper = rmpc::sim::load_scenario(RMPC_SCENARIOS "/paper.toml");
  const auto random = rmpc::sim::load_scenario(RMPC_SCENARIOS "/random.toml");
  rmpc::builder::PackageBuildOptions build;
  build.formulation = rmpc::nlp::Formulation::kWholeArmRmpc;
  const auto package = rmpc::builder::build_package(paper.arm, build);
  if (rmpc::builder::build_package(random.arm, build).hash != package.hash) {
    fmt::print(stderr, "closed_loop_benchmark: paper.toml and random.toml use different arms\n");
    return 1;
  }
  const auto& pkg = package.library.package();

  Runs on_paper, on_random;
  add_run(paper, pkg, on_paper);
  for (int i = 0; i < seeds; ++i)
    add_run(rmpc::sim::reseeded(random, static_cast<std::uint64_t>(i) + 1), pkg, on_random);

  fmt::print(
      "The RMPC's solves in the closed loop (median / p99 / max per solve; targets: median <= 0.5 "
      "ms, p99 <= 3 ms). command: the solves that decide the command; background: those made "
      "while the nominal plan is followed, to keep a takeover's warm start recent; all: "
      "both\n\n| scenario | solves | runs | count | wall ms | CPU ms | Ipopt iterations | "
      "collisions (moving) | fallbacks |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  print_rows("paper.toml", on_paper);
  print_rows(fmt::format("random.toml, seeds 1..{}", seeds), on_random);
  return 0;
}
