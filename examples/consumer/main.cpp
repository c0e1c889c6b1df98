// The consumer's program: solves its arm's reference problem (paper-rmpc, see
// docs/reference-problem.md) for one object passing under the arm, cold from the package's
// initial guess, then one sample later warm from the shifted solution, and prints the command
// u_0 that a controller would send each time.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "my_arm.h"                  // the generated package (rmpc_add_solver_package)
#include "rmpc/config/arm_config.h"  // rmpc::config: the arm file, for R_eff and z_min
#include "rmpc/solver/nlp_solver.h"  // rmpc::solver: Ipopt over the package

namespace {

// Where u_0 and x_1 sit in w, which holds stage k's u_k (4), s_k (3), eps_k (1) and x_{k+1} (4)
// in turn: u_0 is w[0..3], the first planned state x_1 is w[8..11].
constexpr int kU0Offset = 0;
constexpr int kX1Offset = 8;

// p for the arm at x0, heading for theta_ref, with an object of height h under the end effector
// from stage first to stage last: x0, theta_ref, z_req_0..z_req_{N-1}, R_eff, each block where
// the package names it.
std::vector<double> parameters(const rmpc::solver::SolverPackage& package,
                               const rmpc::config::ArmConfig& arm, const double* x0,
                               double theta_ref, double h, int first, int last) {
  std::vector<double> p(package.n_p());
  for (int i = 0; i < 4; ++i) p[package.parameter("x0").offset + i] = x0[i];
  p[package.parameter("theta_ref").offset] = theta_ref;
  const rmpc::solver::ParameterBlock& z_req = package.parameter("z_req");
  for (int k = 0; k < z_req.size; ++k)  // the floor the end effector must clear at stage k (m)
    p[z_req.offset + k] = k >= first && k <= last ? h + arm.delta_z : arm.z_min;
  p[package.parameter("R_eff").offset] = arm.reach_tightened();  // R_arm - delta_v dt (m)
  return p;
}

void print(const char* start, const rmpc::solver::SolveSummary& s,
           const rmpc::solver::Solution& solution) {
  const double* u0 = solution.w.data() + kU0Offset;
  std::printf(
      "%s solve: %s in %d iterations, objective %.6g, u_0 = [%.4f, %.4f, %.4f, %.4f] rad/s\n",
      start, s.status_name, s.iterations, s.objective, u0[0], u0[1], u0[2], u0[3]);
}

}  // namespace

int main() {
  try {
    const rmpc::config::ArmConfig arm = rmpc::config::load_arm_config(MY_ARM_FILE);
    rmpc::solver::NlpSolver solver(RMPC_SOLVER_PACKAGE(my_arm_));
    const rmpc::solver::SolverPackage& package = solver.package();

    const double x0[4] = {-0.3, 0.4, 1.2, -0.5};  // alpha, beta, gamma, theta (rad)
    const double theta_ref = 0.5;                 // the base's heading to reach (rad)
    const double h = 2.5;                         // the object's height (m)
    const auto cold = solver.solve(parameters(package, arm, x0, theta_ref, h, 3, 8));
    print("cold", cold, solver.solution());

    // One sample later: the arm is at the first planned state and the object one stage closer.
    const std::vector<double> w = solver.solution().w;
    const auto warm =
        solver.solve(parameters(package, arm, w.data() + kX1Offset, theta_ref, h, 2, 7),
                     rmpc::solver::NlpSolver::shifted(solver.solution(), package));
    print("warm", warm, solver.solution());
    return cold.success && warm.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
