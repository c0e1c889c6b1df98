// Ipopt over the checked-in package: every reference instance converges to a point whose KKT
// conditions hold when checked with the package's own functions, warm starts are never worse
// than cold ones on the receding horizon, and misuse is reported.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "default_arm_n20.h"
#include "package_eval.h"
#include "reference_instances.h"
#include "rmpc/solver/nlp_solver.h"

namespace {

using rmpc::solver::IpoptOptions;
using rmpc::solver::NlpSolver;
using rmpc::solver::Solution;
using rmpc::solver::SolverPackage;
using rmpc_test::eval;

struct KktResidual {
  double stationarity = 0, feasibility = 0, complementarity = 0;
};

// Ipopt's first-order conditions, in its sign convention:
//   grad f + J' lambda - z_l + z_u = 0,  lbg <= g <= ubg,  lbw <= w <= ubw,
//   z_l (w - lbw) = 0,  z_u (ubw - w) = 0,  and lambda_j of the sign its active bound allows.
KktResidual kkt(const SolverPackage& pkg, const Solution& s, const std::vector<double>& p) {
  KktResidual r;
  auto stat = eval(pkg.grad_f(), {s.w.data(), p.data()});
  const auto jac = eval(pkg.jac_g(), {s.w.data(), p.data()});
  const auto& J = pkg.jac_g();
  for (int c = 0; c < J.cols; ++c)
    for (int k = J.colind[c]; k < J.colind[c + 1]; ++k)
      stat[static_cast<std::size_t>(c)] +=
          jac[static_cast<std::size_t>(k)] * s.lambda[static_cast<std::size_t>(J.row[k])];
  for (int i = 0; i < pkg.n_w(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    r.stationarity = std::max(r.stationarity, std::abs(stat[u] - s.z_l[u] + s.z_u[u]));
    r.feasibility = std::max({r.feasibility, pkg.lbw()[i] - s.w[u], s.w[u] - pkg.ubw()[i]});
    if (!std::isinf(pkg.lbw()[i]))
      r.complementarity = std::max(r.complementarity, std::abs(s.z_l[u] * (s.w[u] - pkg.lbw()[i])));
    if (!std::isinf(pkg.ubw()[i]))
      r.complementarity = std::max(r.complementarity, std::abs(s.z_u[u] * (pkg.ubw()[i] - s.w[u])));
  }
  const auto g = eval(pkg.g(), {s.w.data(), p.data()});
  for (int j = 0; j < pkg.n_g(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    r.feasibility = std::max({r.feasibility, pkg.lbg()[j] - g[u], g[u] - pkg.ubg()[j]});
    // An inequality's multiplier times its distance from the bound it leans on.
    const double lam = s.lambda[u];
    if (pkg.lbg()[j] != pkg.ubg()[j]) {
      const double gap = lam < 0 ? g[u] - pkg.lbg()[j] : pkg.ubg()[j] - g[u];
      if (!std::isinf(gap))
        r.complementarity = std::max(r.complementarity, std::abs(lam * gap));
      else
        r.complementarity = std::max(r.complementarity, std::abs(lam));
    }
  }
  return r;
}

}  // namespace

TEST_CASE("every reference instance converges to a KKT point") {
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_));
  for (int i = 0; i < rmpc_test::kReferenceInstances; ++i) {
    INFO("instance " << i);
    const auto p = rmpc_test::reference_instance(i);
    const auto s = solver.solve(p);
    REQUIRE(s.status == 0);  // Solve_Succeeded
    CHECK(s.iterations > 0);
    CHECK(s.iterations < 200);
    const auto r = kkt(solver.package(), solver.solution(), p);
    CHECK(r.stationarity < 1e-6);
    CHECK(r.feasibility < 1e-7);
    CHECK(r.complementarity < 1e-5);  // Ipopt's tol applies to the scaled complementarity
    CHECK(solver.solution().objective == Approx(s.objective).epsilon(1e-14));
  }
}

TEST_CASE("a warm start never needs more iterations than a cold start on the receding horizon") {
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  int warm_total = 0, cold_total = 0;
  for (int i = 0; i < 10; ++i) {
    std::vector<double> x0;
    Solution previous;
    for (int t = 0; t < 30; ++t) {
      INFO("sequence " << i << " step " << t);
      const auto p = rmpc_test::receding_horizon_step(i, t, x0);
      const auto cold = solver.solve(p);
      REQUIRE(cold.success);
      const auto cold_w = solver.solution().w;
      if (t > 0) {
        const auto warm = solver.solve(p, NlpSolver::shifted(previous, solver.package()));
        REQUIRE(warm.success);
        CHECK(warm.iterations <= cold.iterations);
        // Both are solutions to Ipopt's tolerance; bound_relax_factor lets slacks dip to -1e-8,
        // so objectives near zero agree only in absolute terms.
        CHECK(warm.objective == Approx(cold.objective).epsilon(1e-5).margin(1e-6));
        warm_total += warm.iterations;
        cold_total += cold.iterations;
      }
      previous = solver.solution();
      const int x1 = solver.package().w_block("x").at(0);  // x_1, the first planned state
      x0.assign(cold_w.begin() + x1, cold_w.begin() + x1 + 4);
    }
  }
  WARN("receding horizon: " << warm_total << " warm iterations against " << cold_total << " cold");
  CHECK(2 * warm_total < cold_total);
}

TEST_CASE("the shifted warm start moves every stage one earlier and repeats the last") {
  const SolverPackage pkg = RMPC_SOLVER_PACKAGE(default_arm_n20_);
  Solution s;
  for (int i = 0; i < pkg.n_w(); ++i) {
    s.w.push_back(i);
    s.z_l.push_back(-i);
    s.z_u.push_back(2 * i);
  }
  for (int j = 0; j < pkg.n_g(); ++j) s.lambda.push_back(j);
  const Solution t = NlpSolver::shifted(s, pkg);
  CHECK(t.w[0] == 12);
  CHECK(t.w[227] == 239);
  CHECK(t.w[228] == 228);  // the last stage repeated
  CHECK(t.w[239] == 239);
  CHECK(t.z_l[5] == -17);
  CHECK(t.lambda[0] == 13);
  CHECK(t.lambda[259] == 259);
  CHECK(t.lambda[247] == 247);
}

TEST_CASE("a shift by several stages repeats the last stage in each one left empty") {
  const SolverPackage pkg = RMPC_SOLVER_PACKAGE(default_arm_n20_);
  Solution s;
  for (int i = 0; i < pkg.n_w(); ++i) {
    s.w.push_back(i);
    s.z_l.push_back(-i);
    s.z_u.push_back(2 * i);
  }
  for (int j = 0; j < pkg.n_g(); ++j) s.lambda.push_back(j);
  Solution t;
  NlpSolver::shift(s, pkg, t, 3);
  CHECK(t.w[0] == 36);
  CHECK(t.w[203] == 239);
  for (int stage = 17; stage < 20; ++stage) {
    CHECK(t.w[static_cast<std::size_t>(12 * stage)] == 228);
    CHECK(t.lambda[static_cast<std::size_t>(13 * stage + 12)] == 259);
  }
  CHECK(t.z_u[1] == 2 * 37);
  CHECK_THROWS_WITH(NlpSolver::shift(s, pkg, t, 0), Catch::Contains("not within 1 .. 19"));
  CHECK_THROWS_WITH(NlpSolver::shift(s, pkg, t, 20), Catch::Contains("20 stages"));
}

TEST_CASE("each warm-start option set solves with its own options") {
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned(),
                   IpoptOptions::warm_start(1e-2, 1e-1));
  const int near = solver.add_warm_options(IpoptOptions::warm_start());
  CHECK(near == 1);
  const auto p = rmpc_test::reference_instance(0);
  REQUIRE(solver.solve(p).success);
  const Solution at = solver.solution();
  // From the solution itself: the defaults' small push and mu_init need about no iteration, the
  // large ones walk the barrier parameter down again.
  const auto pushed = solver.solve(p, at, 0);
  const auto close = solver.solve(p, at, near);
  REQUIRE(pushed.success);
  REQUIRE(close.success);
  CHECK(close.iterations < pushed.iterations);
  CHECK(close.objective == Approx(pushed.objective).epsilon(1e-6));
  CHECK_THROWS_WITH(solver.solve(p, at, 2), Catch::Contains("no warm-start option set 2"));
  CHECK_THROWS_WITH(solver.add_warm_options(IpoptOptions().set("mu_init", "low")),
                    Catch::Contains("mu_init"));
}

TEST_CASE("misuse of the solver is reported") {
  CHECK_THROWS_WITH(
      NlpSolver(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions().set("no_such_option", 1)),
      Catch::Contains("no_such_option"));
  CHECK_THROWS_WITH(
      NlpSolver(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions().set("tol", "tight")),
      Catch::Contains("tol"));
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_));
  CHECK_THROWS_WITH(solver.solve({1.0, 2.0}), Catch::Contains("26 parameters, got 2"));
  CHECK_THROWS_WITH(solver.solve(rmpc_test::reference_instance(0), Solution{}),
                    Catch::Contains("warm start"));
  CHECK_THROWS_WITH(rmpc_test::reference_instance(200), Catch::Contains("200"));
}

TEST_CASE("an iteration limit is a failure with Ipopt's status, not an exception") {
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_),
                   IpoptOptions::reference().set("max_iter", 2));
  const auto s = solver.solve(rmpc_test::reference_instance(0));
  CHECK_FALSE(s.success);
  CHECK(std::string(s.status_name) == "Maximum_Iterations_Exceeded");
}

TEST_CASE("an iteration limit counts a warm solve and its cold retry together") {
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  const auto p = rmpc_test::reference_instance(0);
  const auto free = solver.solve(p);
  REQUIRE(free.success);
  REQUIRE(free.iterations > 3);
  // Exactly the iterations it needs: kept (the limit is checked before convergence).
  solver.set_iteration_limit(free.iterations);
  const auto exact = solver.solve(p);
  CHECK(exact.success);
  CHECK_FALSE(exact.out_of_iterations);
  CHECK(exact.iterations == free.iterations);
  // One fewer: stopped at the first iteration past it, as failed, and said so.
  solver.set_iteration_limit(free.iterations - 1);
  for (int i = 0; i < 2; ++i) {  // reused applications too
    const auto cut = solver.solve(p);
    CHECK_FALSE(cut.success);
    CHECK(cut.out_of_iterations);
    CHECK_FALSE(cut.out_of_time);
    CHECK(std::string(cut.status_name) == "User_Requested_Stop");
    CHECK(cut.iterations == free.iterations);
  }
  // A warm start that fails at the warm options' own max_iter leaves the cold retry only what
  // is left of the budget.
  NlpSolver capped(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned(),
                   rmpc::solver::IpoptOptions::warm_start().set("max_iter", 1));
  REQUIRE(capped.solve(p).success);
  rmpc::solver::Solution far = capped.solution();
  for (double& w : far.w) w += 1.0;  // a poor start, which one iteration does not fix
  capped.set_iteration_limit(3);
  const auto both = capped.solve(p, far);
  CHECK_FALSE(both.success);
  CHECK(both.fell_back);
  CHECK(both.out_of_iterations);
  CHECK(both.iterations <= 3 + 1);
  CHECK_THROWS_WITH(solver.set_iteration_limit(-1), Catch::Contains("iteration limit"));
}

TEST_CASE("prepare leaves the limits as they were and the solves as a fresh solver's") {
  const auto p = rmpc_test::reference_instance(3);
  NlpSolver fresh(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  const auto want = fresh.solve(p);
  REQUIRE(want.success);
  NlpSolver prepared(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  prepared.set_iteration_limit(want.iterations);
  prepared.prepare(rmpc_test::reference_instance(0));  // another instance: the same pattern
  const auto got = prepared.solve(p);
  CHECK(got.success);
  CHECK_FALSE(got.out_of_iterations);
  CHECK(got.iterations == want.iterations);
  CHECK(prepared.solution().w == fresh.solution().w);
  CHECK(prepared.solution().lambda == fresh.solution().lambda);
  prepared.set_iteration_limit(want.iterations - 1);  // the limit it had is still there
  CHECK(prepared.solve(p).out_of_iterations);
  CHECK_THROWS_WITH(prepared.prepare({1.0}), Catch::Contains("parameters"));
}

TEST_CASE("a time limit ends a solve, warm or cold, every time it is reached") {
  NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  const auto p = rmpc_test::reference_instance(0);
  REQUIRE(solver.solve(p).success);
  const rmpc::solver::Solution start = NlpSolver::shifted(solver.solution(), solver.package());
  solver.set_time_limit(1e-6);  // over at the first iteration's end
  // Reused applications too (ReOptimizeTNLP), and the warm one without a cold one after it.
  for (int i = 0; i < 3; ++i) {
    const auto cold = solver.solve(p);
    CHECK_FALSE(cold.success);
    CHECK(std::string(cold.status_name) == "User_Requested_Stop");
    CHECK(cold.iterations <= 1);
    const auto warm = solver.solve(p, start);
    CHECK_FALSE(warm.success);
    CHECK_FALSE(warm.fell_back);
    CHECK(std::string(warm.status_name) == "User_Requested_Stop");
    CHECK(warm.out_of_time);
    CHECK_FALSE(warm.out_of_iterations);
  }
  // A limit counts from each solve's start: a generous one, after the expired ones, passes.
  solver.set_time_limit(1e4);
  CHECK(solver.solve(p).success);
  CHECK(solver.solve(p, start).success);
  solver.set_time_limit(0.0);  // none again
  CHECK(solver.solve(p).success);
  CHECK_THROWS_WITH(solver.set_time_limit(-1.0), Catch::Contains("time limit"));
}
