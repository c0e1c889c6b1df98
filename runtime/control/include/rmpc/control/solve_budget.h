// SolveBudget: what bounds an RMPC solve whose result is still used: Ipopt iterations
// (machine-independent, for simulation) or wall-clock time (real time).
#pragma once

namespace rmpc::control {

inline constexpr double kDefaultSolveBudgetMs = 80.0;  // below the sample time
// Ipopt iterations for a warm solve and its cold retry together. Below a single solve's max_iter
// (IpoptOptions::tuned()), so that this budget, not Ipopt's own limit, decides which solves are
// used; at the per-iteration cost bench/solver_benchmark prints ("ms/iter") it takes well under
// kDefaultSolveBudgetMs, so on such a machine the two budgets refuse the same solves.
inline constexpr int kDefaultSolveBudgetIterations = 150;

enum class SolveBudget {
  kIterations,  // solve_budget_iterations: simulation and campaigns, machine-independent
  kWallClock,   // solve_budget_ms: real time
};

}  // namespace rmpc::control
