// The README's "Solve it with Ipopt", complete: a package generated for the arm at build time,
// solved cold and then warm one sample later, with p filled by its named blocks and the command
// u_0 read from the solution.
// Targets: the package (rmpc_add_solver_package(my_arm_pkg CONFIG ... NAME my_arm)) and
// rmpc::solver (find_package(rmpc COMPONENTS solver codegen)).
// tests/CMakeLists.txt compiles and runs it; the README shows the part between the markers.
#include <algorithm>
#include <array>
#include <cstdio>
#include <vector>

#include "my_arm.h"                  // the generated package: my_arm_f, my_arm_g, ...
#include "rmpc/solver/nlp_solver.h"  // NlpSolver, RMPC_SOLVER_PACKAGE

int main() {
  // [readme]
  rmpc::solver::NlpSolver solver(RMPC_SOLVER_PACKAGE(my_arm_), rmpc::solver::IpoptOptions::tuned());
  const rmpc::solver::SolverPackage& pkg = solver.package();

  // p, block by block (docs/reference-problem.md): where the arm is, where the base should turn,
  // the floor the end effector must clear at each stage, the tightened reach.
  std::vector<double> p(pkg.n_p());
  auto at = [&](const char* block) { return p.begin() + pkg.parameter(block).offset; };
  const std::array<double, 4> x0 = {-0.3, 0.4, 1.2, -0.5};  // alpha, beta, gamma, theta (rad)
  std::copy(x0.begin(), x0.end(), at("x0"));
  *at("theta_ref") = 0.5;                        // rad
  std::fill_n(at("z_req"), pkg.horizon(), 0.2);  // m: z_min, no object below the arm
  std::fill_n(at("z_req") + 3, 6, 3.1);          // m: a 3 m object under stages 3..8, + delta_z
  *at("R_eff") = 4.97;                           // m: R_arm - delta_v dt

  // w holds, stage by stage, u_k (4), s_k (3), eps_k (1), x_{k+1} (4): u_0, the command to
  // send now, is w[0..3]; x_1, where the arm will be one sample later, is w[8..11].
  constexpr int kU0 = 0, kX1 = 8;
  auto cold = solver.solve(p);  // cold: from the package's initial guess
  const double* u0 = solver.solution().w.data() + kU0;
  std::printf("cold: %s, u_0 = %.3f %.3f %.3f %.3f rad/s\n", cold.status_name, u0[0], u0[1], u0[2],
              u0[3]);

  // One sample later: the arm at x_1, warm from the solution shifted by one stage.
  const std::vector<double> w = solver.solution().w;
  std::copy(w.begin() + kX1, w.begin() + kX1 + 4, at("x0"));
  auto warm = solver.solve(p, rmpc::solver::NlpSolver::shifted(solver.solution(), pkg));
  // [/readme]
  std::printf("warm: %s in %d iterations\n", warm.status_name, warm.iterations);
  return cold.success && warm.success ? 0 : 1;
}
