#include "rmpc/solver/nlp_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "package_tnlp.h"

namespace rmpc::solver {
namespace {

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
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
  // AMD ordering for MUMPS: the same pivots on these stage-structured systems, less time.
  o.set("mumps_pivot_order", 0);
  return o;
}

struct NlpSolver::Impl {
  explicit Impl(SolverPackage p)
      : package(std::move(p)), app(IpoptApplicationFactory()), tnlp(new PackageTnlp(package)) {}
  SolverPackage package;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<PackageTnlp> tnlp;

  SolveSummary run(const std::vector<double>& p, const Solution* start);
};

NlpSolver::NlpSolver(SolverPackage package, const IpoptOptions& options)
    : impl_(std::make_unique<Impl>(std::move(package))) {
  impl_->app->RethrowNonIpoptException(true);
  set_options(options);
  const auto status = impl_->app->Initialize("");  // "" reads no ipopt.opt from the directory
  if (status != Ipopt::Solve_Succeeded)
    throw std::runtime_error(std::string("Ipopt failed to initialise: ") + status_name(status));
}

NlpSolver::~NlpSolver() = default;

const SolverPackage& NlpSolver::package() const { return impl_->package; }

void NlpSolver::set_options(const IpoptOptions& options) {
  auto& list = *impl_->app->Options();
  for (const auto& [name, value] : options.entries()) {
    bool ok = false;
    std::string shown;
    if (const auto* s = std::get_if<std::string>(&value)) {
      ok = list.SetStringValue(name, *s);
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

SolveSummary NlpSolver::Impl::run(const std::vector<double>& p, const Solution* start) {
  if (static_cast<int>(p.size()) != package.n_p())
    throw std::invalid_argument("NlpSolver: package '" + package.name() + "' takes " +
                                std::to_string(package.n_p()) + " parameters, got " +
                                std::to_string(p.size()));
  if (start && (static_cast<int>(start->w.size()) != package.n_w() ||
                static_cast<int>(start->lambda.size()) != package.n_g() ||
                start->z_l.size() != start->w.size() || start->z_u.size() != start->w.size()))
    throw std::invalid_argument("NlpSolver: warm start does not match package '" +
                                package.name() + "'");
  app->Options()->SetStringValue("warm_start_init_point", start ? "yes" : "no");
  tnlp->set_parameters(p.data());
  tnlp->set_start(start);
  tnlp->reset_timers();
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
  const auto t1 = std::chrono::steady_clock::now();
  tnlp->set_start(nullptr);

  SolveSummary s;
  s.status = static_cast<int>(status);
  s.status_name = status_name(status);
  s.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (auto stats = app->Statistics(); Ipopt::IsValid(stats)) s.iterations = stats->IterationCount();
  s.objective = tnlp->solution().objective;
  s.wall_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  s.callback_ms = 1e3 * tnlp->callback_seconds();
  s.adapter_ms = 1e3 * tnlp->adapter_seconds();
  s.callback_calls = tnlp->callback_calls();
  return s;
}

SolveSummary NlpSolver::solve(const std::vector<double>& p) { return impl_->run(p, nullptr); }

SolveSummary NlpSolver::solve(const std::vector<double>& p, const Solution& start) {
  return impl_->run(p, &start);
}

const Solution& NlpSolver::solution() const { return impl_->tnlp->solution(); }

Solution NlpSolver::shifted(const Solution& s, const SolverPackage& package) {
  auto shift = [](const std::vector<double>& v, int stage) {
    std::vector<double> out(v.size());
    const auto st = static_cast<std::ptrdiff_t>(stage);
    std::copy(v.begin() + st, v.end(), out.begin());
    std::copy(v.end() - st, v.end(), out.end() - st);  // the last stage, repeated
    return out;
  };
  Solution out;
  out.w = shift(s.w, package.stage_w());
  out.z_l = shift(s.z_l, package.stage_w());
  out.z_u = shift(s.z_u, package.stage_w());
  out.lambda = shift(s.lambda, package.stage_g());
  out.objective = s.objective;
  return out;
}

}  // namespace rmpc::solver
