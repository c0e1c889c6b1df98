// closed_loop_benchmark: the RMPC's solves in the closed loop, as rmpc simulate makes them (the
// solver package built or loaded from the cache for the scenario's arm): wall and thread-CPU
// milliseconds and Ipopt iterations per solve, median, p99 (nearest rank) and max, on the paper's
// case and on a seeded batch of random.toml, in one run, beside the targets (median <= 0.5 ms,
// p99 <= 3 ms). On a loaded machine the wall times include the time the solve waited for a core;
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
  int runs = 0, collisions = 0, fallbacks = 0;
};

void add_run(const rmpc::sim::Scenario& sc, const rmpc::solver::SolverPackage& package,
             Solves& out) {
  const rmpc::sim::RunResult r = rmpc::campaign::closed_loop_run("rmpc", sc, &package);
  for (const auto& s : r.samples)
    if (s.solved) {
      out.ms.push_back(s.solve_ms);
      out.cpu_ms.push_back(s.solve_cpu_ms);
      out.iterations.push_back(s.iterations);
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

void print_row(const char* name, Solves s) {
  using rmpc::sim::median;
  using rmpc::sim::nearest_rank;
  if (s.ms.empty()) {
    fmt::print("| {} | {} | 0 | - | - | - | {} | {} |\n", name, s.runs, s.collisions, s.fallbacks);
    return;
  }
  std::sort(s.iterations.begin(), s.iterations.end());
  fmt::print("| {} | {} | {} | {} | {} | {:.0f} / {:.0f} / {:.0f} | {} | {} |\n", name, s.runs,
             s.ms.size(), times(s.ms), times(s.cpu_ms), median(s.iterations),
             nearest_rank(s.iterations, 0.99), s.iterations.back(), s.collisions, s.fallbacks);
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

  Solves on_paper, on_random;
  add_run(paper, pkg, on_paper);
  for (int i = 0; i < seeds; ++i)
    add_run(rmpc::sim::reseeded(random, static_cast<std::uint64_t>(i) + 1), pkg, on_random);

  fmt::print(
      "The RMPC's solves in the closed loop (median / p99 / max per solve; targets: median <= 0.5 "
      "ms, p99 <= 3 ms)\n\n| scenario | runs | solves | wall ms | CPU ms | Ipopt iterations | "
      "collisions (moving) | fallbacks |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
  print_row("paper.toml", on_paper);
  print_row(fmt::format("random.toml, seeds 1..{}", seeds).c_str(), on_random);
  return 0;
}
