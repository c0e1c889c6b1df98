// The horizon-loop form of the solver package (rmpc-codegen --loop) against the straight-line
// form, for N = 1, 3 and 20 and both formulations: the same dimensions, bounds and sparsity, the
// same values of every function on random inputs (to 1e-12 of max(|value|, 1)), and for paper-rmpc
// at N = 20 the same Ipopt solutions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "arm_n1.h"
#include "arm_n3.h"
#include "arm_whole_n1.h"
#include "arm_whole_n3.h"
#include "default_arm_n20.h"
#include "default_arm_whole_n20.h"
#include "loop_arm_n1.h"
#include "loop_arm_n20.h"
#include "loop_arm_n3.h"
#include "loop_arm_whole_n1.h"
#include "loop_arm_whole_n20.h"
#include "loop_arm_whole_n3.h"
#include "package_eval.h"
#include "reference_instances.h"
#include "rmpc/solver/nlp_solver.h"

namespace {

using rmpc::solver::NlpSolver;
using rmpc::solver::PackageFunction;
using rmpc::solver::SolverPackage;
using rmpc_test::eval;

void same_pattern(const PackageFunction& a, const PackageFunction& b) {
  CHECK(a.rows == b.rows);
  CHECK(a.cols == b.cols);
  CHECK(a.colind == b.colind);
  CHECK(a.row == b.row);
  CHECK(b.work_size > 0);
}

void same_values(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  REQUIRE(a.size() == b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(std::abs(a[i]), 1.0));
  CHECK(worst <= tol);
}

void compare(const SolverPackage& straight, const SolverPackage& loop) {
  REQUIRE(straight.n_w() == loop.n_w());
  REQUIRE(straight.n_g() == loop.n_g());
  REQUIRE(straight.n_p() == loop.n_p());
  CHECK(straight.horizon() == loop.horizon());
  for (int i = 0; i < straight.n_w(); ++i) {
    CHECK(straight.lbw()[i] == loop.lbw()[i]);
    CHECK(straight.ubw()[i] == loop.ubw()[i]);
  }
  for (const auto fn : {&SolverPackage::f, &SolverPackage::grad_f, &SolverPackage::g,
                        &SolverPackage::jac_g, &SolverPackage::hess_l, &SolverPackage::w0})
    same_pattern((straight.*fn)(), (loop.*fn)());

  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    INFO("trial " << trial);
    std::vector<double> w(static_cast<std::size_t>(straight.n_w())),
        p(static_cast<std::size_t>(straight.n_p())),
        lambda(static_cast<std::size_t>(straight.n_g()));
    for (double& v : w) v = u(rng);
    for (double& v : p) v = u(rng);
    for (double& v : lambda) v = u(rng);
    const double sigma = 0.5 + 0.25 * u(rng);
    const std::vector<const double*> args{w.data(), p.data(), &sigma, lambda.data()};
    for (const auto fn : {&SolverPackage::f, &SolverPackage::grad_f, &SolverPackage::g,
                          &SolverPackage::jac_g, &SolverPackage::hess_l, &SolverPackage::w0}) {
      const auto& a = (straight.*fn)();
      const auto& b = (loop.*fn)();
      if (fn == &SolverPackage::w0) {
        same_values(eval(a, {p.data()}), eval(b, {p.data()}), 0.0);
        continue;
      }
      same_values(eval(a, args), eval(b, args), 1e-12);
    }
    // A null output is skipped.
    double* none[1] = {nullptr};
    std::vector<double> work(static_cast<std::size_t>(loop.jac_g().work_size));
    CHECK(loop.jac_g().eval(const_cast<const double**>(args.data()), none, work.data()) == 0);
  }
}

}  // namespace

TEST_CASE("the loop form of paper-rmpc equals the straight-line form for N = 1, 3 and 20") {
  SECTION("N = 1") {
    compare(RMPC_SOLVER_PACKAGE(arm_n1_), RMPC_SOLVER_PACKAGE(loop_arm_n1_));
  }
  SECTION("N = 3") {
    compare(RMPC_SOLVER_PACKAGE(arm_n3_), RMPC_SOLVER_PACKAGE(loop_arm_n3_));
  }
  SECTION("N = 20") {
    compare(RMPC_SOLVER_PACKAGE(default_arm_n20_), RMPC_SOLVER_PACKAGE(loop_arm_n20_));
  }
}

TEST_CASE("the loop form of whole-arm-rmpc equals the straight-line form for N = 1, 3 and 20") {
  SECTION("N = 1") {
    compare(RMPC_SOLVER_PACKAGE(arm_whole_n1_), RMPC_SOLVER_PACKAGE(loop_arm_whole_n1_));
  }
  SECTION("N = 3") {
    compare(RMPC_SOLVER_PACKAGE(arm_whole_n3_), RMPC_SOLVER_PACKAGE(loop_arm_whole_n3_));
  }
  SECTION("N = 20") {
    compare(RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), RMPC_SOLVER_PACKAGE(loop_arm_whole_n20_));
  }
}

TEST_CASE("Ipopt over the loop form finds the straight-line form's solutions") {
  NlpSolver straight(RMPC_SOLVER_PACKAGE(default_arm_n20_));
  NlpSolver loop(RMPC_SOLVER_PACKAGE(loop_arm_n20_));
  for (int i = 0; i < rmpc_test::kReferenceInstances; i += 20) {
    INFO("instance " << i);
    const auto p = rmpc_test::reference_instance(i);
    const auto a = straight.solve(p);
    const auto b = loop.solve(p);
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    CHECK(b.objective == Approx(a.objective).epsilon(1e-8).margin(1e-10));
    const auto& wa = straight.solution().w;
    const auto& wb = loop.solution().w;
    REQUIRE(wa.size() == wb.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < wa.size(); ++k) worst = std::max(worst, std::abs(wa[k] - wb[k]));
    CHECK(worst < 1e-6);
  }
}
