#include "rmpc/solver/nlp_solver.h"

#include <malloc.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>

#include "package_tnlp.h"
#include "rmpc/solver/sparse_ldl.h"

namespace rmpc::solver {
namespace {

constexpr const char* kSparseLdl = "rmpc_ldl";

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

}  // namespace

IpoptOptions IpoptOptions::reference() {
  IpoptOptions o;
  o.set("tol", 1e-8)
      .set("hessian_approximation", "exact")
      .set("linear_solver", "mumps")
      .set("max_iter", 200)
      .set("print_level", 0)
      .set("sb", "yes");
  return o;
}

IpoptOptions IpoptOptions::tuned() {
  IpoptOptions o = reference();
  // The project's sparse LDL^T instead of MUMPS (MUMPS stays the fallback), and AMD ordering
  // for MUMPS where it runs: the same pivots on these stage-structured systems, less time.
  // Ipopt refines a step against the full primal-dual system only when its residual asks for it
  // (residual_ratio_max), not once more every time: one linear solve per factorization instead
  // of two (docs/decisions.md, "Ipopt's tuned options").
  o.set("linear_solver", kSparseLdl).set("mumps_pivot_order", 0).set("min_refinement_steps", 0);
  return o;
}

// The defaults keep a warm solve of a problem that barely changes between steps to about one
// iteration; larger pushes or mu_init cost more iterations, smaller ones meet steps that need
// far more than a cold solve (docs/decisions.md, "Warm-start options").
IpoptOptions IpoptOptions::warm_start(double push, double mu_init) {
  IpoptOptions o;
  o.set("warm_start_init_point", "yes")
      .set("warm_start_bound_push", push)
      .set("warm_start_bound_frac", push)
      .set("warm_start_slack_bound_push", push)
      .set("warm_start_slack_bound_frac", push)
      .set("warm_start_mult_bound_push", push)
      .set("mu_init", mu_init);
  return o;
}

namespace {

// A solve that ran again after `first`: its summary counts what both cost.
void add_costs(SolveSummary& again, const SolveSummary& first) {
  again.iterations += first.iterations;
  again.wall_ms += first.wall_ms;
  again.cpu_ms += first.cpu_ms;
  again.callback_ms += first.callback_ms;
  again.adapter_ms += first.adapter_ms;
  again.callback_calls += first.callback_calls;
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

bool uses_sparse_ldl(const IpoptOptions& options) {
  for (const auto& [name, value] : options.entries())
    if (name == "linear_solver") {
      const auto* s = std::get_if<std::string>(&value);
      return s && *s == kSparseLdl;
    }
  return false;
}

// Failures that come from the linear solver rather than the problem.
bool linear_solver_failure(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::Error_In_Step_Computation || s == Ipopt::Unrecoverable_Exception ||
         s == Ipopt::Internal_Error || s == Ipopt::Invalid_Number_Detected;
}

void apply(Ipopt::IpoptApplication& app, const IpoptOptions& options) {
  auto& list = *app.Options();
  for (const auto& [name, value] : options.entries()) {
    bool ok = false;
    std::string shown;
    if (const auto* s = std::get_if<std::string>(&value)) {
      if (name == "linear_solver" && *s == kSparseLdl) {
        register_sparse_ldl_with_ipopt();  // it answers to the name MA27
        ok = list.SetStringValue(name, "ma27");
      } else {
        ok = list.SetStringValue(name, *s);
      }
      shown = *s;
    } else if (const auto* i = std::get_if<int>(&value)) {
      ok = list.SetIntegerValue(name, *i);
      shown = std::to_string(*i);
    } else {
      ok = list.SetNumericValue(name, std::get<double>(value));
      shown = std::to_string(std::get<double>(value));
    }
    if (!ok)
      throw std::invalid_argument("Ipopt rejected option '" + name + "' = " + shown +
                                  " (unknown name, wrong type or value out of range)");
  }
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_app(const IpoptOptions& options,
                                                  const IpoptOptions* warm) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(true);
  apply(*app, options);
  if (warm) apply(*app, *warm);
  const auto status = app->Initialize("");  // "" reads no ipopt.opt from the directory
  if (status != Ipopt::Solve_Succeeded)
    throw std::runtime_error(std::string("Ipopt failed to initialise: ") + status_name(status));
  return app;
}

}  // namespace

void retain_freed_heap() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
}

struct NlpSolver::Impl {
  Impl(SolverPackage p, const IpoptOptions& o, const IpoptOptions& warm_extra)
      : package(std::move(p)),
        options(o),
        cold(make_app(options, nullptr)),
        tnlp(new PackageTnlp(package)) {
    add_warm(warm_extra);
  }
  SolverPackage package;
  IpoptOptions options;
  std::vector<IpoptOptions> warm_options;  // one per warm-start option set
  Ipopt::SmartPtr<Ipopt::IpoptApplication> cold;
  std::vector<Ipopt::SmartPtr<Ipopt::IpoptApplication>> warm;
  // MUMPS, made when the sparse LDL^T first fails in a way Ipopt cannot recover from.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> mumps_cold;
  std::vector<Ipopt::SmartPtr<Ipopt::IpoptApplication>> mumps_warm;
  Ipopt::SmartPtr<PackageTnlp> tnlp;
  int add_warm(const IpoptOptions& extra) {
    warm.push_back(make_app(options, &extra));
    warm_options.push_back(extra);
    mumps_warm.emplace_back();
    // Room for every application, the MUMPS ones too: a solve's first use of one allocates
    // nothing outside Ipopt.
    optimized.reserve(2 * (1 + warm.size()));
    return static_cast<int>(warm.size()) - 1;
  }
  double time_limit_ms = 0.0;
  int iteration_limit = 0;
  int iterations_used = 0;  // by the public solve() call under way
  // Sets the time limit's deadline for the tnlp, from now, and the iteration budget afresh: one
  // per public solve() call.
  void start_clock() {
    iterations_used = 0;
    using namespace std::chrono;
    tnlp->set_deadline(
        time_limit_ms > 0.0
            ? std::optional(steady_clock::now() + duration_cast<steady_clock::duration>(
                                                      duration<double, std::milli>(time_limit_ms)))
            : std::nullopt);
  }
  // Applications that have run OptimizeTNLP on tnlp since their options last changed.
  std::vector<const Ipopt::IpoptApplication*> optimized;

  // A cold solve without start, else a warm one with warm-start option set `set`.
  SolveSummary run(const std::vector<double>& p, const Solution* start, int set);
  SolveSummary optimize(Ipopt::IpoptApplication& app, const Solution* start);
};

NlpSolver::NlpSolver(SolverPackage package, const IpoptOptions& options,
                     const IpoptOptions& warm_options)
    : impl_(std::make_unique<Impl>(std::move(package), options, warm_options)) {}

NlpSolver::~NlpSolver() = default;

const SolverPackage& NlpSolver::package() const {
  return impl_->package;
}

void NlpSolver::set_options(const IpoptOptions& options) {
  for (const auto& [name, value] : options.entries())
    std::visit([&, n = name](const auto& v) { impl_->options.set(n, v); }, value);
  apply(*impl_->cold, options);
  for (std::size_t i = 0; i < impl_->warm.size(); ++i) {
    apply(*impl_->warm[i], options);
    apply(*impl_->warm[i], impl_->warm_options[i]);
    impl_->mumps_warm[i] = nullptr;  // remade with the new options if needed
  }
  impl_->mumps_cold = nullptr;
  impl_->optimized.clear();  // rebuild the algorithms with the new options
}

int NlpSolver::add_warm_options(const IpoptOptions& warm_options) {
  return impl_->add_warm(warm_options);
}

void NlpSolver::set_iteration_limit(int iterations) {
  if (iterations < 0) throw std::invalid_argument("NlpSolver: the iteration limit must be >= 0");
  impl_->iteration_limit = iterations;
}

void NlpSolver::set_time_limit(double ms) {
  if (!(ms >= 0.0)) throw std::invalid_argument("NlpSolver: the time limit must be >= 0 ms");
  impl_->time_limit_ms = ms;
}

SolveSummary NlpSolver::Impl::run(const std::vector<double>& p, const Solution* start, int set) {
  if (static_cast<int>(p.size()) != package.n_p())
    throw std::invalid_argument("NlpSolver: package '" + package.name() + "' takes " +
                                std::to_string(package.n_p()) + " parameters, got " +
                                std::to_string(p.size()));
  if (start && (static_cast<int>(start->w.size()) != package.n_w() ||
                static_cast<int>(start->lambda.size()) != package.n_g() ||
                start->z_l.size() != start->w.size() || start->z_u.size() != start->w.size()))
    throw std::invalid_argument("NlpSolver: warm start does not match package '" + package.name() +
                                "'");
  const auto k = static_cast<std::size_t>(set);
  Ipopt::IpoptApplication& app = start ? *warm[k] : *cold;
  tnlp->set_parameters(p.data());

  SolveSummary s = optimize(app, start);
  if (s.success || !uses_sparse_ldl(options) ||
      !linear_solver_failure(static_cast<Ipopt::ApplicationReturnStatus>(s.status)))
    return s;
  // The sparse LDL^T met a system it could not handle: solve again with MUMPS.
  auto& fallback = start ? mumps_warm[k] : mumps_cold;
  if (!Ipopt::IsValid(fallback)) {
    IpoptOptions o = options;
    o.set("linear_solver", "mumps");
    fallback = make_app(o, start ? &warm_options[k] : nullptr);
  }
  SolveSummary m = optimize(*fallback, start);
  add_costs(m, s);
  m.linear_solver_fallback = true;
  return m;
}

SolveSummary NlpSolver::Impl::optimize(Ipopt::IpoptApplication& app, const Solution* start) {
  tnlp->set_start(start);
  tnlp->reset_timers();
  tnlp->set_iteration_limit(iteration_limit > 0
                                ? std::optional(std::max(0, iteration_limit - iterations_used))
                                : std::nullopt);
  const double c0 = thread_cpu_ms();
  const auto t0 = std::chrono::steady_clock::now();
  // Once an application has built its algorithm for this problem, ReOptimizeTNLP reuses it
  // instead of building it again: the same iterations, without rereading every option.
  const bool again = std::find(optimized.begin(), optimized.end(), &app) != optimized.end();
  const Ipopt::ApplicationReturnStatus status =
      again ? app.ReOptimizeTNLP(tnlp) : app.OptimizeTNLP(tnlp);
  if (!again) optimized.push_back(&app);
  const auto t1 = std::chrono::steady_clock::now();
  const double c1 = thread_cpu_ms();
  tnlp->set_start(nullptr);

  SolveSummary s;
  s.status = static_cast<int>(status);
  s.status_name = status_name(status);
  s.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (auto stats = app.Statistics(); Ipopt::IsValid(stats)) s.iterations = stats->IterationCount();
  s.objective = tnlp->solution().objective;
  s.wall_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  s.cpu_ms = c1 - c0;
  s.callback_ms = 1e3 * tnlp->callback_seconds();
  s.adapter_ms = 1e3 * tnlp->adapter_seconds();
  s.callback_calls = tnlp->callback_calls();
  s.out_of_time = tnlp->stopped_by() == PackageTnlp::Stop::kDeadline;
  s.out_of_iterations = tnlp->stopped_by() == PackageTnlp::Stop::kIterationLimit;
  iterations_used += s.iterations;
  return s;
}

SolveSummary NlpSolver::solve(const std::vector<double>& p) {
  impl_->start_clock();
  return impl_->run(p, nullptr, 0);
}

SolveSummary NlpSolver::solve(const std::vector<double>& p, const Solution& start, int set) {
  if (set < 0 || set >= static_cast<int>(impl_->warm.size()))
    throw std::invalid_argument("NlpSolver: no warm-start option set " + std::to_string(set) +
                                " (there are " + std::to_string(impl_->warm.size()) + ")");
  impl_->start_clock();
  SolveSummary warm = impl_->run(p, &start, set);
  warm.warm_started = true;
  if (warm.success || warm.status == Ipopt::User_Requested_Stop) return warm;  // or out of budget
  SolveSummary cold = impl_->run(p, nullptr, 0);
  cold.warm_started = cold.fell_back = true;
  add_costs(cold, warm);
  return cold;
}

void NlpSolver::prepare(const std::vector<double>& p) {
  Impl& m = *impl_;
  const double time_limit = m.time_limit_ms;
  const int iteration_limit = m.iteration_limit;
  m.time_limit_ms = 0.0;
  m.iteration_limit = 1;  // stops it after two iterations, past every first-time setup
  m.start_clock();
  try {
    m.run(p, nullptr, 0);
  } catch (...) {
    m.time_limit_ms = time_limit;
    m.iteration_limit = iteration_limit;
    throw;
  }
  m.time_limit_ms = time_limit;
  m.iteration_limit = iteration_limit;
}

const Solution& NlpSolver::solution() const {
  return impl_->tnlp->solution();
}

Solution NlpSolver::shifted(const Solution& s, const SolverPackage& package) {
  Solution out;
  shift(s, package, out);
  return out;
}

void NlpSolver::shift(const Solution& s, const SolverPackage& package, Solution& out, int stages) {
  if (stages < 1 || stages >= package.horizon())
    throw std::invalid_argument("NlpSolver::shift: " + std::to_string(stages) +
                                " stages, not within 1 .. " +
                                std::to_string(package.horizon() - 1));
  auto shift_vector = [stages](const std::vector<double>& v, int stage, std::vector<double>& to) {
    to.resize(v.size());
    const auto st = static_cast<std::ptrdiff_t>(stage);
    const auto by = st * stages;
    auto end = std::copy(v.begin() + by, v.end(), to.begin());
    for (int i = 0; i < stages; ++i) end = std::copy(v.end() - st, v.end(), end);
  };
  shift_vector(s.w, package.stage_w(), out.w);
  shift_vector(s.z_l, package.stage_w(), out.z_l);
  shift_vector(s.z_u, package.stage_w(), out.z_u);
  shift_vector(s.lambda, package.stage_g(), out.lambda);
  out.objective = s.objective;
}

}  // namespace rmpc::solver
