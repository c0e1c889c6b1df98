// The sparse LDL^T against dense linear algebra on random symmetric indefinite matrices of KKT
// shape, including singular ones; and inside Ipopt against MUMPS on the reference instances.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "default_arm_n20.h"
#include "rmpc/solver/nlp_solver.h"
#include "rmpc/solver/reference_instances.h"
#include "rmpc/solver/sparse_ldl.h"

namespace {

// [H + delta I, J'; J, 0] with H sparse symmetric, J sparse m x n of full row rank (or not),
// written as triplets with duplicates and a mix of both triangles, as Ipopt passes them.
struct Kkt {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  Eigen::MatrixXd dense;
  void add(int r, int c, double v) {
    rows.push_back(r);
    cols.push_back(c);
    values.push_back(v);
    dense(r, c) += v;
    if (r != c) dense(c, r) += v;
  }
};

Kkt random_kkt(std::mt19937& rng, int nx, int m, bool rank_deficient) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Kkt k;
  k.n = nx + m;
  k.dense = Eigen::MatrixXd::Zero(k.n, k.n);
  for (int i = 0; i < nx; ++i) k.add(i, i, 2.0 + std::abs(u(rng)));
  for (int e = 0; e < 2 * nx; ++e) {
    const int i = static_cast<int>(rng() % nx), j = static_cast<int>(rng() % nx);
    if (i != j) k.add(std::max(i, j), std::min(i, j), 0.3 * u(rng));
  }
  for (int r = 0; r < m; ++r) {
    const int row = nx + r;
    if (rank_deficient && r == m - 1) {  // a copy of the first constraint row: J loses rank
      for (int q = 0; q < nx; ++q)
        if (k.dense(nx, q) != 0.0) k.add(row, q, k.dense(nx, q));
    } else {
      k.add(row, r % nx, 1.0 + std::abs(u(rng)));  // keeps J of full rank
      for (int e = 0; e < 3; ++e) k.add(static_cast<int>(rng() % nx), row, u(rng));  // upper
    }
    k.add(row, row, 0.0);  // Ipopt's explicit zero diagonal
  }
  k.add(0, 0, 0.25);  // a duplicate, to be summed
  return k;
}

int negative_eigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  return static_cast<int>((ev.array() < 0).count());
}

}  // namespace

TEST_CASE("the sparse LDL^T solves KKT systems and reports their inertia") {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const int nx = 5 + trial, m = 2 + trial / 2;
    Kkt k = random_kkt(rng, nx, m, false);
    rmpc::solver::SparseLdl ldl(k.n, k.rows, k.cols);
    const auto f = ldl.factor(k.values);
    INFO("trial " << trial << " delays " << ldl.delayed_pivots());
    WARN("delays " << ldl.delayed_pivots());
    REQUIRE_FALSE(f.singular);
    CHECK(f.negative_eigenvalues == negative_eigenvalues(k.dense));
    CHECK(f.negative_eigenvalues == m);  // H positive definite, J of full rank
    Eigen::VectorXd b = Eigen::VectorXd::Random(k.n);
    std::vector<double> x(b.data(), b.data() + k.n);
    ldl.solve(x);
    const Eigen::VectorXd xe = Eigen::Map<Eigen::VectorXd>(x.data(), k.n);
    CHECK((k.dense * xe - b).norm() <= 1e-12 * (1.0 + b.norm()));
    CHECK((xe - k.dense.lu().solve(b)).norm() <= 1e-10 * (1.0 + xe.norm()));
  }
}

TEST_CASE("a singular KKT matrix is reported as singular") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    Kkt k = random_kkt(rng, 8 + trial, 4, true);
    rmpc::solver::SparseLdl ldl(k.n, k.rows, k.cols);
    CHECK(ldl.factor(k.values).singular);
  }
  // Nearly singular but not singular: a tiny but genuine pivot is kept.
  rmpc::solver::SparseLdl d(2, {0, 1}, {0, 1});
  CHECK_FALSE(d.factor({1.0, 1e-9}).singular);
  CHECK(d.factor({1.0, 0.0}).singular);
  CHECK(d.factor({1.0, std::nan("")}).singular);
}

TEST_CASE("the factorization reuses its analysis for new values") {
  std::mt19937 rng(3);
  Kkt k = random_kkt(rng, 30, 10, false);
  rmpc::solver::SparseLdl ldl(k.n, k.rows, k.cols);
  for (int round = 0; round < 5; ++round) {
    Kkt v = k;
    for (std::size_t e = 0; e < v.values.size(); ++e) v.values[e] *= 1.0 + 0.1 * round;
    v.dense = k.dense * (1.0 + 0.1 * round);
    const auto f = ldl.factor(v.values);
    CHECK(f.negative_eigenvalues == 10);
    std::vector<double> x(static_cast<std::size_t>(k.n), 1.0);
    ldl.solve(x);
    const Eigen::VectorXd xe = Eigen::Map<Eigen::VectorXd>(x.data(), k.n);
    CHECK((v.dense * xe - Eigen::VectorXd::Ones(k.n)).norm() < 1e-11);
  }
  CHECK_THROWS_WITH(ldl.factor({1.0}), Catch::Contains("values"));
  CHECK_THROWS_WITH(rmpc::solver::SparseLdl(2, {0, 5}, {0, 0}), Catch::Contains("outside"));
}

TEST_CASE("inside Ipopt the sparse LDL^T reaches MUMPS' solutions") {
  using rmpc::solver::IpoptOptions;
  using rmpc::solver::NlpSolver;
  NlpSolver ldl(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  NlpSolver mumps(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::reference());
  int same_iterations = 0;
  for (int i = 0; i < rmpc::solver::kReferenceInstances; i += 4) {
    INFO("instance " << i);
    const auto p = rmpc::solver::reference_instance(i);
    const auto a = ldl.solve(p), b = mumps.solve(p);
    REQUIRE(a.status == 0);
    CHECK_FALSE(a.linear_solver_fallback);
    CHECK(a.objective == Approx(b.objective).epsilon(1e-6));
    CHECK(std::abs(a.iterations - b.iterations) <= 2);
    same_iterations += a.iterations == b.iterations;
  }
  WARN(same_iterations << " of 50 instances took as many iterations as with MUMPS");
  CHECK(same_iterations >= 45);
}
