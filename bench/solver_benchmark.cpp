// solver_benchmark: the reference problem paper-rmpc solved by Ipopt over the generated
// packages, with the spec's options (MUMPS) and the tuned ones (the project's sparse LDL^T behind
// Ipopt's MA27 interface) side by side in the same run. Prints successes, median/p90/max
// milliseconds and mean iterations of the 200 cold instances (and writes the reference run to
// --csv FILE), how often the iteration counts agree, where the time goes, the linear solver
// alone on the matrices Ipopt factored, the cost per horizon N = 10 .. 160, a receding-horizon
// sequence warm- against cold-started, and each generated callback: the operations emitted
// beside CasADi's instructions and the nanoseconds per call beside the target
// (--callbacks-only: that part alone).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "casadi_reference.h"
#include "default_arm_n10.h"
#include "default_arm_n160.h"
#include "default_arm_n20.h"
#include "default_arm_n40.h"
#include "default_arm_n80.h"
#include "kkt_capture.h"
#include "reference_instances.h"
#include "rmpc/codegen/function.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/nlp/formulation.h"
#include "rmpc/nlp/package_source.h"
#include "rmpc/solver/nlp_solver.h"
#include "rmpc/solver/sparse_ldl.h"

namespace {

using rmpc::solver::IpoptOptions;
using rmpc::solver::NlpSolver;
using rmpc::solver::SolverPackage;
using rmpc::solver::SolveSummary;
using rmpc_test::KktMatrix;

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
  std::vector<double> ms(double SolveSummary::*field = &SolveSummary::wall_ms) const {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.*field);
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
  rmpc_test::ReferenceInstanceSettings settings;
  settings.horizon = solver.package().horizon();
  for (int i = 0; i < count; ++i)
    b.runs.push_back(solver.solve(rmpc_test::reference_instance(i, settings)));
  return b;
}

void print_batch(const char* label, const Batch& b) {
  const auto ms = b.ms();
  const double total = b.sum(&SolveSummary::wall_ms);
  const double iters = b.mean_iters() * static_cast<double>(b.runs.size());
  fmt::print("{:<28} {:>4}/{:<4} {:>9.2f} {:>9.2f} {:>9.2f} {:>9.2f} {:>8.2f} {:>9.3f}\n", label,
             b.successes(), b.runs.size(), percentile(ms, 0.5), percentile(ms, 0.9),
             *std::max_element(ms.begin(), ms.end()), percentile(b.ms(&SolveSummary::cpu_ms), 0.5),
             b.mean_iters(), total / iters);
}

// Wall-clock times, and the median of the CPU time the solving thread got (what a quiet machine
// would see as wall-clock time).
void print_header() {
  fmt::print("{:<28} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9}\n", "", "success", "median ms",
             "p90 ms", "max ms", "cpu ms", "iters", "ms/iter");
}

// Nanoseconds per call of the generated functions at one point. Each round times every function
// once, over enough calls to last at least 2 ms, one function after the other, so that a load
// that comes and goes touches all of them alike; a load can only add time, so the best round is
// the cost of the call itself, and the median says how much the load moved it.
struct CallTiming {
  double best_ns = 0, median_ns = 0;
};
std::vector<CallTiming> time_calls(const std::vector<const rmpc::solver::PackageFunction*>& fns,
                                   const std::vector<int>& n_out, const double** arg, int rounds) {
  using Clock = std::chrono::steady_clock;
  std::vector<std::vector<double>> out, work;
  std::vector<int> reps;
  out.reserve(fns.size());
  work.reserve(fns.size());
  reps.reserve(fns.size());
  for (std::size_t k = 0; k < fns.size(); ++k) {
    out.emplace_back(static_cast<std::size_t>(n_out[k]));
    work.emplace_back(static_cast<std::size_t>(std::max(1, fns[k]->work_size)));
  }
  auto seconds = [&](std::size_t k, int n) {
    double* res[1] = {out[k].data()};
    const auto t0 = Clock::now();
    for (int r = 0; r < n; ++r) fns[k]->eval(arg, res, work[k].data());
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  for (std::size_t k = 0; k < fns.size(); ++k) {
    int n = 16;
    while (seconds(k, n) < 2e-3) n *= 2;
    reps.push_back(n);
  }
  std::vector<std::vector<double>> ns(fns.size());
  for (auto& v : ns) v.reserve(static_cast<std::size_t>(rounds));
  for (int round = 0; round < rounds; ++round)
    for (std::size_t k = 0; k < fns.size(); ++k)
      ns[k].push_back(1e9 * seconds(k, reps[k]) / reps[k]);
  std::vector<CallTiming> t;
  t.reserve(ns.size());
  for (const auto& v : ns) t.push_back({*std::min_element(v.begin(), v.end()), percentile(v, 0.5)});
  return t;
}

// The generated callbacks at instance 0's solution: the operations the generator emits for the
// checked-in package (generated_drift_test keeps the two the same) beside CasADi's instructions,
// and the time per call beside CasADi's and the target.
void print_callbacks(NlpSolver& reference) {
  const SolverPackage& pkg = reference.package();
  const auto p0 = rmpc_test::reference_instance(0);
  reference.solve(p0);
  const auto& sol = reference.solution();
  const double sigma = 1.0;
  const double* arg[4] = {sol.w.data(), p0.data(), &sigma, sol.lambda.data()};
  auto function = [&](const std::string& name) -> const rmpc::solver::PackageFunction* {
    if (name == "f") return &pkg.f();
    if (name == "grad_f") return &pkg.grad_f();
    if (name == "g") return &pkg.g();
    if (name == "jac_g") return &pkg.jac_g();
    if (name == "hess_l") return &pkg.hess_l();
    throw std::invalid_argument("solver_benchmark: no callback '" + name + "'");
  };
  std::vector<const rmpc::solver::PackageFunction*> fns;
  fns.reserve(std::size(rmpc::bench::kCasadiReference));
  for (const auto& ref : rmpc::bench::kCasadiReference) fns.push_back(function(ref.function));
  std::vector<int> n_out;
  n_out.reserve(fns.size());
  for (const auto* fn : fns) n_out.push_back(fn->nnz());
  constexpr int kRounds = 31;
  const std::vector<CallTiming> t = time_calls(fns, n_out, arg, kRounds);

  const auto arm = rmpc::config::load_arm_config(RMPC_DEFAULT_ARM);
  const auto generator = rmpc::nlp::solver_package(
      rmpc::nlp::make_nlp(rmpc::nlp::Formulation::kPaperRmpc, arm.rmpc_options(pkg.horizon())),
      "ops", {});
  fmt::print(
      "\nGenerated callbacks at instance 0's solution, N = {}: operations emitted (and with the "
      "output stores) against CasADi 3.7.2's SX instructions (target: no more); ns per call, the "
      "best of {} interleaved rounds of at least 2 ms each (median beside it), against CasADi's "
      "generated C (target: 0.8 of it for g, jac_g, hess_l)\n",
      pkg.horizon(), kRounds);
  fmt::print("  {:<7} {:>6} {:>7} {:>7} {:>6}  {:>7} {:>7} {:>7} {:>6}  {}\n", "", "ops", "+writes",
             "CasADi", "ratio", "ns", "median", "CasADi", "ratio", "target");
  for (std::size_t k = 0; k < fns.size(); ++k) {
    const auto& ref = rmpc::bench::kCasadiReference[k];
    int ops = -1, with_writes = -1;
    for (const auto& f : generator.functions())
      if (f.name() == ref.function) {
        ops = f.n_operations();
        with_writes = static_cast<int>(f.algorithm().instructions.size());
      }
    const std::string ops_verdict = with_writes <= ref.instructions ? "met" : "NOT met";
    std::string ns_target = "-";
    if (ref.target_ns > 0)
      ns_target = fmt::format("<= {:.0f} ns: {}", ref.target_ns,
                              t[k].best_ns <= ref.target_ns ? "met" : "NOT met");
    fmt::print(
        "  {:<7} {:>6} {:>7} {:>7} {:>6.2f}  {:>7.0f} {:>7.0f} {:>7.0f} {:>6.2f}  ops {}; {}\n",
        ref.function, ops, with_writes, ref.instructions,
        static_cast<double>(with_writes) / ref.instructions, t[k].best_ns, t[k].median_ns, ref.ns,
        t[k].best_ns / ref.ns, ops_verdict, ns_target);
  }
}

// Same iteration counts and the largest relative objective difference of b against a.
struct Agreement {
  int same_iterations = 0;
  double objective = 0.0;
};
Agreement agreement(const Batch& a, const Batch& b) {
  Agreement g;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    g.same_iterations += a.runs[i].iterations == b.runs[i].iterations;
    g.objective = std::max(g.objective, std::abs(a.runs[i].objective - b.runs[i].objective) /
                                            std::max(1.0, std::abs(a.runs[i].objective)));
  }
  return g;
}

// The linear solver alone on the matrices Ipopt factored: each is factored (from its own AMD
// analysis, as each solve starts) and solved as Ipopt does behind MA27, without refinement, many
// times over; medians over the matrices of the per-call medians, in microseconds.
struct KernelTiming {
  int matrices = 0, n = 0, triplets = 0, nnz_l = 0, singular = 0;
  double factor_us = 0.0, solve_us = 0.0;
};
KernelTiming time_kernel(const std::vector<KktMatrix>& captured) {
  using Clock = std::chrono::steady_clock;
  KernelTiming t;
  std::vector<double> factor_us, solve_us;
  for (const KktMatrix& m : captured) {
    rmpc::solver::SparseLdl ldl(m.n, m.rows, m.cols);
    if (ldl.factor(m.values, m.pivtol).singular) {
      ++t.singular;
      continue;
    }
    const std::vector<double> rhs(static_cast<std::size_t>(m.n), 1.0);
    std::vector<double> b, f, s;
    for (int r = 0; r < 15; ++r) {
      const auto t0 = Clock::now();
      ldl.factor(m.values, m.pivtol);
      const auto t1 = Clock::now();
      b = rhs;
      const auto t2 = Clock::now();
      ldl.solve(b, false);
      const auto t3 = Clock::now();
      f.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      s.push_back(std::chrono::duration<double, std::micro>(t3 - t2).count());
    }
    factor_us.push_back(percentile(f, 0.5));
    solve_us.push_back(percentile(s, 0.5));
    t.n = m.n;
    t.triplets = static_cast<int>(m.rows.size());
    t.nnz_l = ldl.nnz_l();
  }
  t.matrices = static_cast<int>(factor_us.size());
  t.factor_us = percentile(factor_us, 0.5);
  t.solve_us = percentile(solve_us, 0.5);
  return t;
}

// Solves the first count instances with the tuned solver, capturing what Ipopt factored in the
// first `captured` of them, and counting factorizations and solves per iteration in all.
struct TunedRun {
  Batch batch;
  KernelTiming kernel;
  double factorizations_per_iter = 0.0, solves_per_iter = 0.0;
};
TunedRun run_tuned(NlpSolver& solver, int count, int captured) {
  TunedRun t;
  rmpc_test::ReferenceInstanceSettings settings;
  settings.horizon = solver.package().horizon();
  std::vector<KktMatrix> matrices;
  const auto calls0 = rmpc::solver::ma27_calls();
  std::optional<rmpc_test::KktCapture> capture;
  capture.emplace(matrices);
  for (int i = 0; i < count; ++i) {
    if (i == captured) capture.reset();
    t.batch.runs.push_back(solver.solve(rmpc_test::reference_instance(i, settings)));
  }
  capture.reset();
  const auto calls1 = rmpc::solver::ma27_calls();
  const double iters = t.batch.mean_iters() * static_cast<double>(t.batch.runs.size());
  t.factorizations_per_iter =
      static_cast<double>(calls1.factorizations - calls0.factorizations) / iters;
  t.solves_per_iter = static_cast<double>(calls1.solves - calls0.solves) / iters;
  t.kernel = time_kernel(matrices);
  return t;
}

double ms_per_iter(const Batch& b) {
  return b.sum(&SolveSummary::wall_ms) / (b.mean_iters() * static_cast<double>(b.runs.size()));
}

// The kernel's share of one Ipopt iteration of the tuned solver.
double kernel_us_per_iter(const TunedRun& t) {
  return t.factorizations_per_iter * t.kernel.factor_us + t.solves_per_iter * t.kernel.solve_us;
}

void print_where(const char* label, const Batch& b) {
  const double w = b.sum(&SolveSummary::wall_ms), c = b.sum(&SolveSummary::callback_ms),
               a = b.sum(&SolveSummary::adapter_ms);
  int fallbacks = 0;
  for (const auto& r : b.runs) fallbacks += r.linear_solver_fallback;
  fmt::print("{:<28} callbacks {:.2f}%, adapter {:.2f}%, Ipopt {:.2f}%; MUMPS fallbacks {}\n",
             label, 100 * c / w, 100 * a / w, 100 * (w - c - a) / w, fallbacks);
}

struct Horizon {
  int n;
  SolverPackage package;
};

}  // namespace

namespace {

// NOLINTNEXTLINE(readability-function-size): the benchmark's tables, printed in order
int run(int argc, char** argv) {
  std::string csv_path;
  int count = rmpc_test::kReferenceInstances;
  bool callbacks_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) {
      csv_path = argv[++i];
    } else if (a == "--instances" && i + 1 < argc) {
      count = std::clamp(std::stoi(argv[++i]), 1, rmpc_test::kReferenceInstances);
    } else if (a == "--callbacks-only") {
      callbacks_only = true;
    } else {
      fmt::print(stderr,
                 "usage: solver_benchmark [--csv FILE] [--instances K] [--callbacks-only]\n"
                 "  --csv FILE        write instance,iters,obj,status,ms of the reference run\n"
                 "  --instances K     solve the first K of the 200 instances (default 200)\n"
                 "  --callbacks-only  only the generated callbacks' operations and times\n");
      return a == "--help" ? 0 : 2;
    }
  }
  // MUMPS allocates at every factorization; both solvers run with freed heap kept in the process.
  rmpc::solver::retain_freed_heap();
  const int captured = std::min(count, 10);

  NlpSolver reference(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::reference());
  NlpSolver tuned(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  const SolverPackage& pkg = reference.package();
  fmt::print(
      "paper-rmpc, default arm, N = {}: {} variables, {} constraints, jac_g nnz {}, "
      "hess_l nnz {}; allocator {}\n\n",
      pkg.horizon(), pkg.n_w(), pkg.n_g(), pkg.jac_g().nnz(), pkg.hess_l().nnz(), RMPC_ALLOCATOR);
  if (callbacks_only) {
    print_callbacks(reference);
    return 0;
  }

  // 1. Cold solves: the contract's options (MUMPS) and the tuned ones (the sparse LDL^T).
  const Batch ref = solve_all(reference, count);
  const TunedRun tun = run_tuned(tuned, count, captured);
  const Agreement agree = agreement(ref, tun.batch);
  fmt::print("Cold solves, N = 20: spec options (tol 1e-8, exact Hessian, MUMPS, max_iter 200)\n");
  fmt::print("against tuned (linear_solver rmpc_ldl: the project's sparse LDL^T)\n");
  print_header();
  print_batch("reference (MUMPS)", ref);
  print_batch("tuned (sparse LDL^T)", tun.batch);
  // This machine's cores are shared with other guests, which take them for seconds at a time: the
  // median of one pass moves by up to 30% between runs. Each instance's fastest of three passes
  // (the same iterations each time) is the cost of the solve itself.
  Batch best = tun.batch;
  for (int pass = 0; pass < 2; ++pass) {
    const Batch again = solve_all(tuned, count);
    for (std::size_t i = 0; i < best.runs.size(); ++i)
      if (again.runs[i].wall_ms < best.runs[i].wall_ms) best.runs[i] = again.runs[i];
  }
  print_batch("tuned, best of 3 passes", best);
  fmt::print(
      "tuned/reference median time {:.3f}; same iteration count on {}/{}; objectives agree to "
      "{:.1e} relative\n",
      percentile(tun.batch.ms(), 0.5) / percentile(ref.ms(), 0.5), agree.same_iterations,
      ref.runs.size(), agree.objective);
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
  fmt::print("\nWhere the time goes (N = 20, all instances)\n");
  print_where("reference (MUMPS)", ref);
  print_where("tuned (sparse LDL^T)", tun.batch);

  // 2. The linear solver alone on what Ipopt factored.
  {
    const KernelTiming& k = tun.kernel;
    const double per_iter_us = kernel_us_per_iter(tun);
    fmt::print(
        "\nSparse LDL^T alone, N = 20: {} matrices Ipopt factored in instances 0..{} (n {}, {} "
        "triplets, nnz(L) {}; {} singular, not timed)\n",
        k.matrices, captured - 1, k.n, k.triplets, k.nnz_l, k.singular);
    fmt::print("  factorization {:.1f} us, solve {:.1f} us, factorization + solve {:.1f} us\n",
               k.factor_us, k.solve_us, k.factor_us + k.solve_us);
    fmt::print(
        "  per Ipopt iteration: {:.2f} factorizations, {:.2f} solves = {:.1f} us, {:.1f}% of the "
        "tuned {:.3f} ms/iter (MUMPS: {:.3f} ms/iter)\n",
        tun.factorizations_per_iter, tun.solves_per_iter, per_iter_us,
        100 * per_iter_us / (1e3 * ms_per_iter(tun.batch)), ms_per_iter(tun.batch),
        ms_per_iter(ref));
  }

  // 3. Horizons: the cost should grow linearly with N.
  // The other horizons on the first 50 instances: enough for the trend, at a quarter of the time.
  const int per_horizon = std::min(count, 50);
  fmt::print(
      "\nCold solves per horizon (N = 20: all {} instances, others the first {}), MUMPS against "
      "the sparse LDL^T:\nmedian wall and CPU ms, wall ms per iteration, and the sparse LDL^T "
      "alone (factorization + solve)\n",
      count, per_horizon);
  fmt::print("{:>5} {:>6} {:>8} {:>26} {:>26} {:>10} {:>9}\n", "N", "n", "nnz(L)",
             "MUMPS: wall    cpu   /iter", "LDL^T: wall    cpu   /iter", "same iters", "f+s us");
  {
    std::vector<Horizon> horizons;
    horizons.push_back({10, RMPC_SOLVER_PACKAGE(default_arm_n10_)});
    horizons.push_back({20, RMPC_SOLVER_PACKAGE(default_arm_n20_)});
    horizons.push_back({40, RMPC_SOLVER_PACKAGE(default_arm_n40_)});
    horizons.push_back({80, RMPC_SOLVER_PACKAGE(default_arm_n80_)});
    horizons.push_back({160, RMPC_SOLVER_PACKAGE(default_arm_n160_)});
    for (const Horizon& h : horizons) {
      const bool n20 = h.n == 20;
      std::unique_ptr<NlpSolver> m, t;
      if (!n20) {
        m = std::make_unique<NlpSolver>(h.package, IpoptOptions::reference());
        t = std::make_unique<NlpSolver>(h.package, IpoptOptions::tuned());
      }
      const Batch mb = n20 ? ref : solve_all(*m, per_horizon);
      const TunedRun tr = n20 ? tun : run_tuned(*t, per_horizon, captured);
      fmt::print(
          "{:>5} {:>6} {:>8} {:>12.2f} {:>7.2f} {:>6.3f} {:>12.2f} {:>7.2f} {:>6.3f} {:>6}/{:<3} "
          "{:>9.1f}\n",
          h.n, tr.kernel.n, tr.kernel.nnz_l, percentile(mb.ms(), 0.5),
          percentile(mb.ms(&SolveSummary::cpu_ms), 0.5), ms_per_iter(mb),
          percentile(tr.batch.ms(), 0.5), percentile(tr.batch.ms(&SolveSummary::cpu_ms), 0.5),
          ms_per_iter(tr.batch), agreement(mb, tr.batch).same_iterations, mb.runs.size(),
          tr.kernel.factor_us + tr.kernel.solve_us);
    }
  }

  // 4. Receding horizon: each step starts where the previous plan's first state ended; warm
  // starts from the previous step's solution, shifted, with each linear solver.
  NlpSolver mumps_warm(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::reference());
  const int sequences = std::min(count, 10), steps = 30;
  Batch cold_rh, warm_rh, mumps_rh;
  int warm_worse = 0;
  for (int i = 0; i < sequences; ++i) {
    std::vector<double> x0;
    rmpc::solver::Solution previous, previous_mumps;
    for (int t = 0; t < steps; ++t) {
      const auto p = rmpc_test::receding_horizon_step(i, t, x0);
      const SolveSummary c = tuned.solve(p);
      const auto cold_w = tuned.solution().w;
      if (t > 0) {
        const SolveSummary w = tuned.solve(p, NlpSolver::shifted(previous, tuned.package()));
        cold_rh.runs.push_back(c);
        warm_rh.runs.push_back(w);
        warm_worse += w.iterations > c.iterations;
        mumps_rh.runs.push_back(
            mumps_warm.solve(p, NlpSolver::shifted(previous_mumps, mumps_warm.package())));
      } else {
        mumps_warm.solve(p);
      }
      previous = tuned.solution();
      previous_mumps = mumps_warm.solution();
      const int x1 = tuned.package().w_block("x").at(0);  // x_1, the first planned state
      x0.assign(cold_w.begin() + x1, cold_w.begin() + x1 + 4);
    }
  }
  fmt::print("\nReceding horizon, N = 20, {} sequences of {} steps\n", sequences, steps - 1);
  print_header();
  print_batch("tuned, cold-started", cold_rh);
  print_batch("tuned, warm-started", warm_rh);
  print_batch("MUMPS, warm-started", mumps_rh);
  fmt::print(
      "warm/cold median time {:.2f}; warm needed more iterations than cold on {} of {} steps\n",
      percentile(warm_rh.ms(), 0.5) / percentile(cold_rh.ms(), 0.5), warm_worse,
      warm_rh.runs.size());

  // 5. Callbacks at instance 0's solution.
  print_callbacks(reference);
  return 0;
}

}  // namespace

// A failure (a package that does not load, a bad argument) is a message and exit status 1.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fputs("solver_benchmark: ", stderr);
    std::fputs(e.what(), stderr);
    std::fputs("\n", stderr);
    return 1;
  }
}
