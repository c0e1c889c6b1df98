// NlpSolver: Ipopt over a generated solver package. Cold solves start from the package's
// initial guess w0(p); warm solves from a previous solution, primal and dual, typically shifted
// by one stage for a receding horizon. Cold and warm solves run in two Ipopt applications, so
// the warm start's options never leak into a cold solve. Buffers are sized at construction.
#pragma once

#include <memory>
#include <vector>

#include "rmpc/solver/ipopt_options.h"
#include "rmpc/solver/solver_package.h"

namespace rmpc::solver {

// A primal-dual point of the NLP.
struct Solution {
  std::vector<double> w, lambda, z_l, z_u;
  double objective = 0.0;
};

struct SolveSummary {
  int status = -1;  // Ipopt's ApplicationReturnStatus
  const char* status_name = "";
  bool success = false;  // solved, or solved to the acceptable level
  int iterations = 0;
  double objective = 0.0;
  double wall_ms = 0.0;      // the whole OptimizeTNLP call
  double cpu_ms = 0.0;       // the calling thread's CPU time in it (robust to a loaded machine)
  double callback_ms = 0.0;  // inside the generated functions
  double adapter_ms = 0.0;   // in the TNLP methods around them (copies, bookkeeping)
  int callback_calls = 0;
  bool warm_started = false;  // began from the given start
  bool fell_back = false;     // the warm solve failed and a cold solve followed (both counted)
  bool linear_solver_fallback = false;  // the sparse LDL^T failed; MUMPS solved (both counted)
  bool out_of_time = false;             // stopped by the time limit (NlpSolver::set_time_limit)
  bool out_of_iterations = false;       // stopped by the iteration limit (set_iteration_limit)
};

// MUMPS allocates and frees its work arrays at every factorization; with glibc's defaults the
// freed memory goes back to the kernel each time, and the page faults of getting it again cost
// more than the factorization on these small systems. This keeps freed heap in the process
// (M_TRIM_THRESHOLD, M_MMAP_THRESHOLD, M_TOP_PAD). Process-wide, so it is the caller's choice;
// the benchmark and the controller make it. (Under tcmalloc, see cmake/RmpcAllocator.cmake, it
// is a no-op: tcmalloc keeps freed memory in its caches anyway.)
void retain_freed_heap();

class NlpSolver {
 public:
  // options apply to every solve, warm_options on top of them to warm solves. Throws
  // std::invalid_argument naming an option Ipopt rejects.
  explicit NlpSolver(SolverPackage package, const IpoptOptions& options = IpoptOptions::reference(),
                     const IpoptOptions& warm_options = IpoptOptions::warm_start());
  ~NlpSolver();
  NlpSolver(const NlpSolver&) = delete;
  NlpSolver& operator=(const NlpSolver&) = delete;

  const SolverPackage& package() const;
  // Further options for every solve, e.g. between solves; same errors as the constructor.
  void set_options(const IpoptOptions& options);
  // A wall-clock budget for each solve() call, warm start and any cold solve after it together
  // (0: none). Checked at the end of every Ipopt iteration, so a solve ends within one
  // iteration of it, as failed (status User_Requested_Stop). Ipopt's own max_cpu_time does not
  // serve: it counts from the application's first solve once ReOptimizeTNLP reuses it.
  void set_time_limit(double ms);
  // An iteration budget for each solve() call, warm start and any cold solve after it together
  // (0: none): a solve is stopped, as failed (User_Requested_Stop), at the first Ipopt iteration
  // past it, so one converging within it is kept. Unlike the time limit it does not depend on
  // the machine or its load. Ipopt's max_iter still bounds each warm or cold solve on its own.
  void set_iteration_limit(int iterations);

  // p has n_p() values (throws std::invalid_argument otherwise).
  SolveSummary solve(const std::vector<double>& p);
  // Another set of warm-start options, on top of the options as the constructor's are: for a
  // caller that knows how far each problem is from the one its start solved. Returns the set's
  // number for solve(p, start, set); the constructor's is set 0. Throws as the constructor.
  int add_warm_options(const IpoptOptions& warm_options);
  // Warm solve with warm-start option set `set`; if it fails (e.g. at the warm options'
  // iteration cap) a cold solve follows, and the summary adds up both. Throws
  // std::invalid_argument for a set add_warm_options did not return.
  SolveSummary solve(const std::vector<double>& p, const Solution& start, int set = 0);
  const Solution& solution() const;
  // Does ahead of time what the first solve of this problem would otherwise do inside its time:
  // Ipopt builds the cold solve's algorithm, and the linear solver orders and analyses the
  // problem's sparsity pattern. By a cold solve at p (n_p() values; throws as solve) stopped
  // after two iterations, whatever its time and iteration limits, and not reported; the
  // solution it leaves is not one. Later solves take the same iterations to the same digits.
  void prepare(const std::vector<double>& p);

  // The previous solution moved one stage earlier, its last stage repeated: the receding
  // horizon's warm start.
  static Solution shifted(const Solution& s, const SolverPackage& package);
  // The same into `out`, moved `stages` stages earlier (1 .. horizon - 1; std::invalid_argument
  // otherwise), the last stage repeated in each stage left empty, reusing out's buffers: no
  // allocation once they have the sizes. `out` must not be `s`.
  static void shift(const Solution& s, const SolverPackage& package, Solution& out, int stages = 1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpc::solver
