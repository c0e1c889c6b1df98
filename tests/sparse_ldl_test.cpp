// The sparse LDL^T against LAPACK's dense LDL^T (dsytrf, Bunch-Kaufman pivoting) on random
// symmetric indefinite matrices of KKT shape, well-conditioned, nearly singular and singular
// (solution, inertia, singularity flag), and on the matrices Ipopt factors; and inside Ipopt
// against MUMPS on the 200 reference instances.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "default_arm_n20.h"
#include "kkt_capture.h"
#include "reference_instances.h"
#include "rmpc/solver/nlp_solver.h"
#include "rmpc/solver/sparse_ldl.h"

extern "C" {
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info);
}

namespace {

// LAPACK's LDL^T of a dense symmetric matrix: the inertia from the 1x1 and 2x2 blocks of D, the
// smallest of their eigenvalues' magnitudes (zero: exactly singular), and the solution of A x = b.
struct DenseLdl {
  int negative = 0;
  double smallest = 0.0;
  Eigen::VectorXd x;
};

DenseLdl lapack_ldl(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.rows()), one = 1, lwork = 64 * n;
  Eigen::MatrixXd f = a;
  std::vector<int> ipiv(static_cast<std::size_t>(n));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  int info = 0;
  dsytrf_("L", &n, f.data(), &n, ipiv.data(), work.data(), &lwork, &info);
  REQUIRE(info >= 0);
  DenseLdl d;
  d.smallest = INFINITY;
  for (int k = 0; k < n; ++k) {
    if (ipiv[static_cast<std::size_t>(k)] > 0) {
      d.negative += f(k, k) < 0;
      d.smallest = std::min(d.smallest, std::abs(f(k, k)));
    } else {  // a 2x2 block in rows k, k + 1
      const Eigen::Matrix2d block{{f(k, k), f(k + 1, k)}, {f(k + 1, k), f(k + 1, k + 1)}};
      const Eigen::Vector2d ev =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(block).eigenvalues();
      d.negative += static_cast<int>((ev.array() < 0).count());
      d.smallest = std::min(d.smallest, ev.cwiseAbs().minCoeff());
      ++k;
    }
  }
  d.x = b;
  if (info == 0) dsytrs_("L", &n, &one, f.data(), &n, ipiv.data(), d.x.data(), &n, &info);
  return d;
}

Eigen::VectorXd solve(const rmpc::solver::SparseLdl& ldl, const Eigen::VectorXd& b) {
  std::vector<double> x(b.data(), b.data() + b.size());
  ldl.solve(x);
  return Eigen::Map<Eigen::VectorXd>(x.data(), b.size());
}

double backward_error(const Eigen::MatrixXd& a, const Eigen::VectorXd& x,
                      const Eigen::VectorXd& b) {
  return (a * x - b).lpNorm<Eigen::Infinity>() /
         (a.cwiseAbs().rowwise().sum().maxCoeff() * x.lpNorm<Eigen::Infinity>() +
          b.lpNorm<Eigen::Infinity>());
}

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

// With dependence >= 0 the last constraint row is the first one plus dependence times random
// entries: 0 makes J rank-deficient (the matrix singular), a small value nearly so.
Kkt random_kkt(std::mt19937& rng, int nx, int m, double dependence = -1.0) {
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
    if (dependence >= 0.0 && r == m - 1) {  // (nearly) a copy of the first constraint row
      for (int q = 0; q < nx; ++q)
        if (k.dense(nx, q) != 0.0) k.add(row, q, k.dense(nx, q) * (1.0 + dependence * u(rng)));
    } else {
      k.add(row, r % nx, 1.0 + std::abs(u(rng)));  // keeps J of full rank
      for (int e = 0; e < 3; ++e) k.add(static_cast<int>(rng() % nx), row, u(rng));  // upper
    }
    k.add(row, row, 0.0);  // Ipopt's explicit zero diagonal
  }
  k.add(0, 0, 0.25);  // a duplicate, to be summed
  return k;
}

}  // namespace

TEST_CASE("the sparse LDL^T solves KKT systems and reports their inertia as LAPACK does") {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const int nx = 5 + trial, m = 2 + trial / 2;
    Kkt k = random_kkt(rng, nx, m);
    rmpc::solver::SparseLdl ldl(k.n, k.rows, k.cols);
    const auto f = ldl.factor(k.values);
    INFO("trial " << trial);
    REQUIRE_FALSE(f.singular);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(k.n);
    const DenseLdl dense = lapack_ldl(k.dense, b);
    CHECK(f.negative_eigenvalues == dense.negative);
    CHECK(f.negative_eigenvalues == m);  // H positive definite, J of full rank
    const Eigen::VectorXd x = solve(ldl, b);
    CHECK(backward_error(k.dense, x, b) <= 1e-14);
    CHECK((x - dense.x).norm() <= 1e-10 * (1.0 + x.norm()));
  }
}

TEST_CASE("a nearly singular KKT matrix keeps its tiny pivots and its inertia") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    // Eigenvalues of order -dependence^2: down to 1e-12 against entries of order 1.
    const double dependence = std::pow(10.0, -3.0 - trial % 4);
    Kkt k = random_kkt(rng, 10 + trial, 5, dependence);
    rmpc::solver::SparseLdl ldl(k.n, k.rows, k.cols);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(k.n);
    const DenseLdl dense = lapack_ldl(k.dense, b);
    INFO("trial " << trial << ", dependence " << dependence << ", LAPACK's smallest pivot "
                  << dense.smallest);
    const auto f = ldl.factor(k.values);
    REQUIRE_FALSE(f.singular);
    CHECK(f.negative_eigenvalues == dense.negative);
    CHECK(f.negative_eigenvalues == 5);
    CHECK(backward_error(k.dense, solve(ldl, b), b) <= 1e-12);
  }
  rmpc::solver::SparseLdl d(2, {0, 1}, {0, 1});
  CHECK_FALSE(d.factor({1.0, 1e-9}).singular);
  // A pivot within pivtol eps of the largest entry is judged against its own row and column:
  // here they hold nothing larger, so it is kept.
  rmpc::solver::SparseLdl t(3, {0, 1, 2}, {0, 1, 2});
  const auto tiny = t.factor({1.0, 1e-30, -1.0});
  CHECK_FALSE(tiny.singular);
  CHECK(tiny.negative_eigenvalues == 1);
}

TEST_CASE("a singular KKT matrix is reported as singular") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    Kkt k = random_kkt(rng, 8 + trial, 4, 0.0);
    const DenseLdl dense = lapack_ldl(k.dense, Eigen::VectorXd::Ones(k.n));
    INFO("trial " << trial);
    CHECK(dense.smallest <= 1e-14 * k.dense.cwiseAbs().maxCoeff());  // LAPACK agrees
    rmpc::solver::SparseLdl ldl(k.n, k.rows, k.cols);
    CHECK(ldl.factor(k.values).singular);
  }
  rmpc::solver::SparseLdl d(2, {0, 1}, {0, 1});
  CHECK(d.factor({1.0, 0.0}).singular);
  CHECK(d.factor({1.0, std::nan("")}).singular);
}

TEST_CASE("on the matrices Ipopt factors the sparse LDL^T has LAPACK's inertia") {
  // Instance 57 ends on systems whose pivots, in AMD's order, cancel: the delays are exercised.
  rmpc::solver::NlpSolver solver(RMPC_SOLVER_PACKAGE(default_arm_n20_),
                                 rmpc::solver::IpoptOptions::tuned());
  std::vector<rmpc_test::KktMatrix> captured;
  const auto summary = [&] {
    const rmpc_test::KktCapture capture(captured);
    return solver.solve(rmpc_test::reference_instance(57));
  }();
  REQUIRE(summary.success);
  REQUIRE(captured.size() >= static_cast<std::size_t>(summary.iterations));
  int delayed = 0, singular = 0;
  for (std::size_t i = 0; i < captured.size(); ++i) {
    const auto& m = captured[i];
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m.n, m.n);
    for (std::size_t e = 0; e < m.rows.size(); ++e) {
      a(m.rows[e], m.cols[e]) += m.values[e];
      if (m.rows[e] != m.cols[e]) a(m.cols[e], m.rows[e]) += m.values[e];
    }
    rmpc::solver::SparseLdl ldl(m.n, m.rows, m.cols);
    const auto f = ldl.factor(m.values, m.pivtol);
    delayed += ldl.delayed_pivots() > 0;
    INFO("matrix " << i << " of " << captured.size());
    if (f.singular) {
      ++singular;
      continue;
    }
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(m.n);
    CHECK(f.negative_eigenvalues == lapack_ldl(a, b).negative);
    CHECK(backward_error(a, solve(ldl, b), b) <= 1e-12);
  }
  CHECK(delayed > 0);
  CHECK(singular < static_cast<int>(captured.size()) / 4);
}

TEST_CASE("the factorization reuses its analysis for new values") {
  std::mt19937 rng(3);
  Kkt k = random_kkt(rng, 30, 10);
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

TEST_CASE("inside Ipopt the sparse LDL^T reaches MUMPS' solutions on the 200 instances") {
  using rmpc::solver::IpoptOptions;
  using rmpc::solver::NlpSolver;
  NlpSolver ldl(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::tuned());
  NlpSolver mumps(RMPC_SOLVER_PACKAGE(default_arm_n20_), IpoptOptions::reference());
  int same_iterations = 0;
  for (int i = 0; i < rmpc_test::kReferenceInstances; ++i) {
    INFO("instance " << i);
    const auto p = rmpc_test::reference_instance(i);
    const auto a = ldl.solve(p), b = mumps.solve(p);
    REQUIRE(a.status == 0);
    CHECK_FALSE(a.linear_solver_fallback);
    CHECK(a.objective == Approx(b.objective).epsilon(1e-6));
    CHECK(std::abs(a.iterations - b.iterations) <= 2);
    same_iterations += a.iterations == b.iterations;
  }
  WARN(same_iterations << " of 200 instances took as many iterations as with MUMPS");
  CHECK(same_iterations >= 195);
}
