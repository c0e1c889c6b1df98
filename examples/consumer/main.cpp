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

// p for the arm at x0, heading for theta_ref, with an object of height h under the end effector
// from stage first to stage last: x0, theta_ref, z_req_0..z_req_{N-1}, R_eff, each block where
// the package names it (my_arm.h: MY_ARM_P_X0, MY_ARM_P_Z_REQ(k), ...).
std::vector<double> parameters(const rmpc::solver::SolverPackage& package,
                               const rmpc::config::ArmConfig& arm, const double* x0,
                               double theta_ref, double h, int first, int last) {
  std::vector<double> p(package.n_p());
  for (int i = 0; i < 4; ++i) p[package.p_block("x0").at(0, i)] = x0[i];
  p[package.p_block("theta_ref").at(0)] = theta_ref;
  const rmpc::solver::LayoutBlock& z_req = package.p_block("z_req");
  for (int k = 0; k < z_req.stages; ++k)  // the floor the end effector must clear at stage k (m)
    p[z_req.at(k)] = k >= first && k <= last ? h + arm.delta_z : arm.z_min;
  p[package.p_block("R_eff").at(0)] = arm.reach_tightened();  // R_arm - delta_v dt (m)
  return p;
}

void print(const char* start, const rmpc::solver::SolveSummary& s,
           const rmpc::solver::SolverPackage& package, const rmpc::solver::Solution& solution) {
  // u_0, the command to send now: block u of w at stage 0.
  const double* u0 = solution.w.data() + package.w_block("u").at(0);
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
    print("cold", cold, package, solver.solution());

    // One sample later: the arm is at the first planned state x_1 (block x of w at stage 0) and
    // the object one stage closer.
    const std::vector<double> w = solver.solution().w;
    const auto warm = solver.solve(
        parameters(package, arm, w.data() + package.w_block("x").at(0), theta_ref, h, 2, 7),
        rmpc::solver::NlpSolver::shifted(solver.solution(), package));
    print("warm", warm, package, solver.solution());
    return cold.success && warm.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
