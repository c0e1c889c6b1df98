// The README's "Solve it with Ipopt", complete: a package generated for the arm at build time,
// solved cold and then warm one sample later, with p filled by its named blocks and the command
// u_0 read from the solution by name.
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

  // p, block by block, each found by name (my_arm.h lists them with their meaning and unit; at(k)
  // is where stage k's starts): where the arm is, where the base should turn, the floor the end
  // effector must clear at each stage, the tightened reach.
  std::vector<double> p(pkg.n_p());
  auto at = [&](const char* block, int k = 0) { return p.begin() + pkg.p_block(block).at(k); };
  const std::array<double, 4> x0 = {-0.3, 0.4, 1.2, -0.5};  // alpha, beta, gamma, theta (rad)
  std::copy(x0.begin(), x0.end(), at("x0"));
  *at("theta_ref") = 0.5;  // rad
  for (int k = 0; k < pkg.horizon(); ++k)
    *at("z_req", k) = k >= 3 && k <= 8 ? 3.1 : 0.2;  // m: a 3 m object (+ delta_z), else z_min
  *at("R_eff") = 4.97;                               // m: R_arm - delta_v dt

  // w by name too: u_0, the command to send now, and x_1, where the arm is one sample later.
  const int u0_at = pkg.w_block("u").at(0), x1_at = pkg.w_block("x").at(0);
  auto cold = solver.solve(p);  // cold: from the package's initial guess
  const double* u0 = solver.solution().w.data() + u0_at;
  std::printf("cold: %s, u_0 = %.3f %.3f %.3f %.3f rad/s\n", cold.status_name, u0[0], u0[1], u0[2],
              u0[3]);

  // One sample later: the arm at x_1, warm from the solution shifted by one stage.
  const std::vector<double> w = solver.solution().w;
  std::copy(w.begin() + x1_at, w.begin() + x1_at + 4, at("x0"));
  auto warm = solver.solve(p, rmpc::solver::NlpSolver::shifted(solver.solution(), pkg));
  // [/readme]
  std::printf("warm: %s in %d iterations\n", warm.status_name, warm.iterations);
  return cold.success && warm.success ? 0 : 1;
}
