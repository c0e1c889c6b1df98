// solver_benchmark: the reference problem paper-rmpc solved by Ipopt over the generated
// packages. Prints successes, median/p90/max milliseconds and mean iterations of the 200 cold
// instances with the spec's options (and writes them to --csv FILE), the median per horizon,
// the same with the tuned options, a receding-horizon sequence warm- against cold-started, where
// the time goes, and the cost of each generated callback.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "default_arm_n10.h"
#include "default_arm_n20.h"
#include "default_arm_n40.h"
#include "default_arm_n80.h"
#include "rmpc/solver/nlp_solver.h"
#include "rmpc/solver/reference_instances.h"

namespace {

using rmpc::solver::IpoptOptions;
using rmpc::solver::NlpSolver;
using rmpc::solver::SolverPackage;
using rmpc::solver::SolveSummary;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Batch {
  std::vector<SolveSummary> runs;
  std::vector<double> ms() const {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.wall_ms);
    return v;
  }
  int successes() const {
    return static_cast<int>(
        std::count_if(runs.begin(), runs.end(), [](auto& r) { return r.success; }));
  }
  double mean_iters() const {
    double s = 0;
    for (const auto& r : runs) s += r.iterations;
    return runs.empty() ? 0.0 : s / static_cast<double>(runs.size());
  }
  double sum(double SolveSummary::*field) const {
    double s = 0;
    for (const auto& r : runs) s += r.*field;
    return s;
  }
};

Batch solve_all(NlpSolver& solver, int count) {
  Batch b;
  rmpc::solver::ReferenceInstanceSettings settings;
  settings.horizon = solver.package().horizon();
  for (int i = 0; i < count; ++i)
    b.runs.push_back(solver.solve(rmpc::solver::reference_instance(i, settings)));
  return b;
}

void print_batch(const char* label, const Batch& b) {
  const auto ms = b.ms();
  const double total = b.sum(&SolveSummary::wall_ms);
  const double iters = b.mean_iters() * static_cast<double>(b.runs.size());
  fmt::print("{:<28} {:>4}/{:<4} {:>9.2f} {:>9.2f} {:>9.2f} {:>8.2f} {:>9.3f}\n", label,
             b.successes(), b.runs.size(), percentile(ms, 0.5), percentile(ms, 0.9),
             *std::max_element(ms.begin(), ms.end()), b.mean_iters(), total / iters);
}

void print_header() {
  fmt::print("{:<28} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9}\n", "", "success", "median ms", "p90 ms",
             "max ms", "iters", "ms/iter");
}

// Nanoseconds per call of one generated function, at the point w, p (and sigma, lambda).
double ns_per_call(const rmpc::solver::PackageFunction& fn, const double** arg, int n_out) {
  std::vector<double> out(static_cast<std::size_t>(n_out)),
      work(static_cast<std::size_t>(std::max(1, fn.work_size)));
  double* res[1] = {out.data()};
  int reps = 1000;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) fn.eval(arg, res, work.data());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > 0.05) return 1e9 * s / reps;
    reps *= 4;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path;
  int count = rmpc::solver::kReferenceInstances;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) {
      csv_path = argv[++i];
    } else if (a == "--instances" && i + 1 < argc) {
      count = std::clamp(std::stoi(argv[++i]), 1, rmpc::solver::kReferenceInstances);
    } else {
      fmt::print(stderr,
                 "usage: solver_benchmark [--csv FILE] [--instances K]\n"
                 "  --csv FILE      write instance,iters,obj,status,ms of the reference run\n"
                 "  --instances K   solve the first K of the 200 instances (default 200)\n");
      return a == "--help" ? 0 : 2;
    }
  }

  NlpSolver reference(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::reference());
  const SolverPackage& pkg = reference.package();
  fmt::print(
      "paper-rmpc, default arm, N = {}: {} variables, {} constraints, jac_g nnz {}, "
      "hess_l nnz {}\n\n",
      pkg.horizon(), pkg.n_w(), pkg.n_g(), pkg.jac_g().nnz(), pkg.hess_l().nnz());

  // 1. The contract: cold solves with the spec's options.
  const Batch ref = solve_all(reference, count);
  fmt::print("Cold solves, spec options (tol 1e-8, exact Hessian, MUMPS, max_iter 200)\n");
  print_header();
  print_batch("N = 20, reference", ref);
  if (!csv_path.empty()) {
    std::ofstream csv(csv_path);
    csv << "instance,iters,obj,status,ms\n";
    for (std::size_t i = 0; i < ref.runs.size(); ++i) {
      const auto& r = ref.runs[i];
      csv << fmt::format("{},{},{:.17g},{},{:.4f}\n", i, r.iterations, r.objective, r.status_name,
                         r.wall_ms);
    }
    if (!csv) {
      fmt::print(stderr, "solver_benchmark: cannot write '{}'\n", csv_path);
      return 1;
    }
  }
  const double wall = ref.sum(&SolveSummary::wall_ms), cb = ref.sum(&SolveSummary::callback_ms),
               ad = ref.sum(&SolveSummary::adapter_ms);
  fmt::print(
      "\nWhere the time goes (N = 20, reference, all instances): callbacks {:.2f}%, adapter "
      "{:.2f}%, Ipopt with MUMPS {:.2f}%\n",
      100 * cb / wall, 100 * ad / wall, 100 * (wall - cb - ad) / wall);

  // 2. Horizons.
  fmt::print("\nCold solves per horizon, spec options\n");
  print_header();
  {
    NlpSolver n10(RMPC_SOLVER_PACKAGE(default_arm_n10_));
    print_batch("N = 10", solve_all(n10, count));
    print_batch("N = 20", ref);
    NlpSolver n40(RMPC_SOLVER_PACKAGE(default_arm_n40_));
    print_batch("N = 40", solve_all(n40, count));
    NlpSolver n80(RMPC_SOLVER_PACKAGE(default_arm_n80_));
    print_batch("N = 80", solve_all(n80, count));
  }

  // 3. Tuned: the sparse LDL^T instead of MUMPS, and freed heap kept in the process (from here
  // on; it matters for MUMPS, which allocates at every factorization).
  rmpc::solver::retain_freed_heap();
  NlpSolver tuned(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  const Batch tun = solve_all(tuned, count);
  int same_iters = 0;
  double max_obj_diff = 0;
  for (std::size_t i = 0; i < ref.runs.size(); ++i) {
    same_iters += ref.runs[i].iterations == tun.runs[i].iterations;
    max_obj_diff = std::max(max_obj_diff, std::abs(ref.runs[i].objective - tun.runs[i].objective) /
                                              std::max(1.0, std::abs(ref.runs[i].objective)));
  }
  fmt::print("\nCold solves, tuned (linear_solver rmpc_ldl: the project's sparse LDL^T)\n");
  print_header();
  print_batch("N = 20, reference", ref);
  print_batch("N = 20, tuned", tun);
  fmt::print(
      "tuned/reference median time {:.2f}; same iteration count on {}/{}; objectives agree "
      "to {:.1e} relative\n",
      percentile(tun.ms(), 0.5) / percentile(ref.ms(), 0.5), same_iters, ref.runs.size(),
      max_obj_diff);
  {
    const double w = tun.sum(&SolveSummary::wall_ms), c = tun.sum(&SolveSummary::callback_ms),
                 a = tun.sum(&SolveSummary::adapter_ms);
    int fallbacks = 0;
    for (const auto& r : tun.runs) fallbacks += r.linear_solver_fallback;
    fmt::print(
        "where the time goes (tuned): callbacks {:.2f}%, adapter {:.2f}%, Ipopt with the sparse "
        "LDL^T {:.2f}%; MUMPS fallbacks {}\n",
        100 * c / w, 100 * a / w, 100 * (w - c - a) / w, fallbacks);
  }

  // 4. Receding horizon: each step starts where the previous plan's first state ended.
  const int sequences = std::min(count, 10), steps = 30;
  Batch cold_rh, warm_rh;
  int warm_worse = 0;
  for (int i = 0; i < sequences; ++i) {
    std::vector<double> x0;
    rmpc::solver::Solution previous;
    for (int t = 0; t < steps; ++t) {
      const auto p = rmpc::solver::receding_horizon_step(i, t, x0);
      const SolveSummary c = tuned.solve(p);
      const auto cold_w = tuned.solution().w;
      if (t > 0) {
        const SolveSummary w = tuned.solve(p, NlpSolver::shifted(previous, tuned.package()));
        cold_rh.runs.push_back(c);
        warm_rh.runs.push_back(w);
        warm_worse += w.iterations > c.iterations;
        previous = tuned.solution();
      } else {
        previous = tuned.solution();
      }
      x0.assign(cold_w.begin() + rmpc::solver::kFirstStateOffset,
                cold_w.begin() + rmpc::solver::kFirstStateOffset + 4);
    }
  }
  fmt::print("\nReceding horizon, {} sequences of {} steps, tuned options\n", sequences, steps - 1);
  print_header();
  print_batch("cold-started", cold_rh);
  print_batch("warm-started (shifted)", warm_rh);
  fmt::print(
      "warm/cold median time {:.2f}; warm needed more iterations than cold on {} of {} steps\n",
      percentile(warm_rh.ms(), 0.5) / percentile(cold_rh.ms(), 0.5), warm_worse,
      warm_rh.runs.size());

  // 5. Callbacks at instance 0's solution.
  reference.solve(rmpc::solver::reference_instance(0));
  const auto& sol = reference.solution();
  const auto p0 = rmpc::solver::reference_instance(0);
  const double sigma = 1.0;
  const double* arg[4] = {sol.w.data(), p0.data(), &sigma, sol.lambda.data()};
  fmt::print("\nGenerated callbacks at instance 0 (ns per call)\n");
  fmt::print("  f       {:>8.0f}\n", ns_per_call(pkg.f(), arg, 1));
  fmt::print("  grad_f  {:>8.0f}\n", ns_per_call(pkg.grad_f(), arg, pkg.n_w()));
  fmt::print("  g       {:>8.0f}\n", ns_per_call(pkg.g(), arg, pkg.n_g()));
  fmt::print("  jac_g   {:>8.0f}   nnz {}\n", ns_per_call(pkg.jac_g(), arg, pkg.jac_g().nnz()),
             pkg.jac_g().nnz());
  fmt::print("  hess_l  {:>8.0f}   nnz {}\n", ns_per_call(pkg.hess_l(), arg, pkg.hess_l().nnz()),
             pkg.hess_l().nnz());
  return 0;
}
