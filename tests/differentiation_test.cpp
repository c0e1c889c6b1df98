// Automatic differentiation: forward, reverse, gradient, sparse Jacobian and Lagrangian Hessian
// against finite differences, against each other and against the arm's hand-derived Jacobian;
// the cheap gradient bound; work and nonzeros that scale with the structure; misuse errors.
#include "rmpc/codegen/differentiation.h"

#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

#include "chain_rollout.h"
#include "random_expr.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/model/arm_kinematics.h"

namespace {

namespace cg = rmpc::codegen;
using Catch::Matchers::Contains;
using cg::Expr;
using cg::ExprMatrix;
using cg::forward;
using cg::Function;
using cg::gradient;
using cg::jacobian;
using cg::lagrangian_hessian;
using cg::reverse;

constexpr double kStep = 1e-6;   // central differences: error ~ h^2 f''' + eps f / h
constexpr double kFdTol = 1e-6;  // relative, with an absolute floor of the same size
constexpr double kExactTol = 1e-12;

Eigen::MatrixXd dense(const cg::Sparsity& sp, const std::vector<double>& nz) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(sp.rows(), sp.cols());
  const auto rc = sp.triplets();
  for (std::size_t k = 0; k < rc.size(); ++k) m(rc[k].first, rc[k].second) = nz[k];
  return m;
}

// Central differences of output 0 of f with respect to input `in`, the other inputs fixed.
Eigen::MatrixXd fd_jacobian(const Function& f, std::vector<std::vector<double>> args, int in,
                            double h) {
  auto& x = args[static_cast<std::size_t>(in)];
  Eigen::MatrixXd J(f.nnz_out(0), static_cast<Eigen::Index>(x.size()));
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double xj = x[j];
    x[j] = xj + h;
    const auto plus = f(args)[0];
    x[j] = xj - h;
    const auto minus = f(args)[0];
    x[j] = xj;
    for (int i = 0; i < f.nnz_out(0); ++i)
      J(i, static_cast<Eigen::Index>(j)) = (plus[i] - minus[i]) / (2 * h);
  }
  return J;
}

bool close(double got, double want, double tol) {
  return std::abs(got - want) <= tol * (1 + std::abs(want));
}

// Compares an exact derivative with finite differences at steps h and 2h. Where those two
// disagree, the function has a kink or a jump inside the stencil (abs, fmin, if_else, ...) and
// differences prove nothing, so the entry is counted as skipped instead.
struct FdComparison {
  int compared = 0;
  int skipped = 0;
  void check(const Eigen::MatrixXd& exact, const Eigen::MatrixXd& fd, const Eigen::MatrixXd& fd2) {
    REQUIRE(exact.rows() == fd.rows());
    REQUIRE(exact.cols() == fd.cols());
    for (Eigen::Index i = 0; i < fd.rows(); ++i)
      for (Eigen::Index j = 0; j < fd.cols(); ++j) {
        if (!close(fd2(i, j), fd(i, j), kFdTol)) {
          ++skipped;
          continue;
        }
        ++compared;
        INFO("entry (" << i << ", " << j << "): exact " << exact(i, j) << ", fd " << fd(i, j));
        CHECK(close(exact(i, j), fd(i, j), kFdTol));
      }
  }
};

// Tolerance of a computed sum a_1 + ... + a_n: relative to the sum of the magnitudes, so that
// cancellation does not make a correct result look wrong.
double sum_scale(const Eigen::VectorXd& terms) {
  return 1 + terms.cwiseAbs().sum();
}

std::string invalid_argument_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

// sum_k ||p_k - target||^2 over the end-effector positions of a single-shooting rollout.
struct SingleShootingCost {
  std::vector<Expr> vars, target;
  Expr f;
};
SingleShootingCost single_shooting_cost(int n) {
  const Function roll = rmpc::testing::single_shooting_rollout(n);
  SingleShootingCost c;
  c.vars = roll.input(0).symbols;
  c.vars.insert(c.vars.end(), roll.input(1).symbols.begin(), roll.input(1).symbols.end());
  c.target = cg::to_std(cg::symbols("target", 3));
  const auto& p = roll.output(0).value.nonzeros();
  c.f = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) c.f += sqr(p[k] - c.target[k % 3]);
  return c;
}

// Interpreter operations of the gradient over those of the function itself.
double gradient_cost_ratio(const Expr& f, const std::vector<Expr>& vars,
                           const std::vector<Expr>& params) {
  std::vector<Function::Input> in{{"x", vars}};
  if (!params.empty()) in.push_back({"p", params});
  const Function F("f", in, {{"f", f}});
  const Function G("g", in, {{"g", gradient(f, vars)}});
  return static_cast<double>(G.n_operations()) / F.n_operations();
}

// The operations occurring in the expressions.
std::set<cg::Op> ops_of(const std::vector<Expr>& roots) {
  std::set<cg::Op> ops;
  std::unordered_set<const void*> seen;
  std::vector<Expr> stack = roots;
  while (!stack.empty()) {
    const Expr e = stack.back();
    stack.pop_back();
    if (!seen.insert(e.node()).second) continue;
    ops.insert(e.op());
    for (int k = 0; k < e.arity(); ++k) stack.push_back(e.dep(k));
  }
  return ops;
}

}  // namespace

TEST_CASE("derivatives of random expressions match finite differences and each other") {
  constexpr int kExprs = 150, kPoints = 2, n = 3, m = 3;
  const auto x = cg::to_std(cg::symbols("x", n));
  const auto v = cg::to_std(cg::symbols("v", n));
  const auto w = cg::to_std(cg::symbols("w", m));
  FdComparison fdc;
  std::set<cg::Op> ops;
  std::size_t nodes = 0;
  for (int seed = 0; seed < kExprs; ++seed) {
    INFO("seed " << seed);
    rmpc::testing::RandomExpr gen(static_cast<std::uint32_t>(seed), x);
    std::vector<Expr> f;
    f.reserve(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) f.push_back(gen(6));
    const auto fo = ops_of(f);
    ops.insert(fo.begin(), fo.end());
    for (const Expr& fi : f) nodes += fi.n_nodes();
    const Function F("f", {{"x", x}}, {{"f", f}});
    const ExprMatrix J = jacobian(f, x);
    const Function D("d", {{"x", x}, {"v", v}, {"w", w}},
                     {{"J", J},
                      {"fwd", forward(f, x, v)},
                      {"rev", reverse(f, x, w)},
                      {"grad", gradient(f[0], x)}});
    for (int pt = 0; pt < kPoints; ++pt) {
      const auto xp = gen.point(n), vp = gen.point(n), wp = gen.point(m);
      const auto r = D({xp, vp, wp});
      const Eigen::MatrixXd Jad = dense(J.sparsity(), r[0]);
      fdc.check(Jad, fd_jacobian(F, {xp}, 0, kStep), fd_jacobian(F, {xp}, 0, 2 * kStep));

      // J v is the forward sweep, J^T w the reverse sweep, row 0 of J the gradient.
      const Eigen::Map<const Eigen::VectorXd> ev(vp.data(), n), ew(wp.data(), m);
      for (int i = 0; i < m; ++i)
        CHECK(std::abs(r[1][i] - Jad.row(i).dot(ev)) <=
              kExactTol * sum_scale(Jad.row(i).transpose().cwiseProduct(ev)));
      for (int j = 0; j < n; ++j) {
        CHECK(std::abs(r[2][j] - Jad.col(j).dot(ew)) <=
              kExactTol * sum_scale(Jad.col(j).cwiseProduct(ew)));
        CHECK(std::abs(r[3][j] - Jad(0, j)) <= kExactTol * (1 + std::abs(Jad(0, j))));
      }
      // And the two sweeps agree without J: w . (J v) = (J^T w) . v.
      const Eigen::Map<const Eigen::VectorXd> fwd(r[1].data(), m), rev(r[2].data(), n);
      CHECK(std::abs(ew.dot(fwd) - rev.dot(ev)) <=
            kExactTol * (1 + (ew.cwiseAbs().transpose() * Jad.cwiseAbs() * ev.cwiseAbs())(0)));
    }
  }
  WARN("Jacobian entries compared with finite differences: "
       << fdc.compared << ", skipped " << fdc.skipped << " at kinks; "
       << nodes / static_cast<std::size_t>(kExprs * m) << " nodes per expression");
  // Every operation of the table occurs, so every partial derivative has been exercised.
  for (const auto& oi : cg::kOpTable) {
    INFO(oi.name);
    CHECK(ops.count(oi.op));
  }
  CHECK(fdc.skipped * 50 < fdc.compared);  // skipping is the exception
}

TEST_CASE("the Lagrangian Hessian is lower triangular and matches differences of the gradient") {
  constexpr int kExprs = 80, n = 4, m = 2;
  const auto x = cg::to_std(cg::symbols("x", n));
  const auto lambda = cg::to_std(cg::symbols("lambda", m));
  const Expr sigma = Expr::symbol("sigma");
  std::vector<Expr> seeds{sigma};
  seeds.insert(seeds.end(), lambda.begin(), lambda.end());
  FdComparison fdc;
  for (int seed = 0; seed < kExprs; ++seed) {
    INFO("seed " << seed);
    rmpc::testing::RandomExpr gen(static_cast<std::uint32_t>(1000 + seed), x);
    const Expr f = gen(4);
    const std::vector<Expr> g{gen(4), gen(4)};
    const ExprMatrix H = lagrangian_hessian(f, g, x, sigma, lambda);
    REQUIRE(H.rows() == n);
    REQUIRE(H.cols() == n);
    CHECK(H.sparsity().is_lower_triangular());

    std::vector<Expr> roots{f};
    roots.insert(roots.end(), g.begin(), g.end());
    const std::vector<Expr> grad = reverse(roots, x, seeds);
    const std::vector<Function::Input> in{{"x", x}, {"sigma", {sigma}}, {"lambda", lambda}};
    const Function G("grad", in, {{"grad", grad}});
    const Function FH("hess", in, {{"H", H}, {"J", jacobian(grad, x)}});
    const std::vector<std::vector<double>> args{
        gen.point(n), {gen.uniform(0.5, 2.0)}, gen.point(m)};
    const auto r = FH(args);
    const Eigen::MatrixXd Hl = dense(H.sparsity(), r[0]);
    const Eigen::MatrixXd Jg = dense(FH.sparsity_out(1), r[1]);
    // The full Hessian, mirrored from the lower triangle.
    Eigen::MatrixXd Hfull = Hl + Hl.transpose();
    Hfull.diagonal() = Hl.diagonal();
    fdc.check(Hfull, fd_jacobian(G, args, 0, kStep), fd_jacobian(G, args, 0, 2 * kStep));
    // The lower triangle is exactly the Jacobian of the gradient there.
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j)
        CHECK(std::abs(Hl(i, j) - Jg(i, j)) <= kExactTol * (1 + std::abs(Jg(i, j))));
  }
  WARN("Hessian entries compared with finite differences: " << fdc.compared << ", skipped "
                                                            << fdc.skipped << " at kinks");
  CHECK(fdc.skipped * 50 < fdc.compared);
}

TEST_CASE("the Jacobian of the arm's points matches the hand-derived one") {
  const rmpc::model::LinkLengths L;
  const auto q = cg::symbols("q", 4);
  const auto qs = cg::to_std(q);
  const auto pts = rmpc::model::arm_points<Expr>(L, q);
  const ExprMatrix J2 = jacobian(cg::to_std(pts.p2), qs), J3 = jacobian(cg::to_std(pts.p3), qs),
                   J4 = jacobian(cg::to_std(pts.p4), qs);
  // Structure: p2 depends on alpha and theta (its height on alpha only), p3 adds beta, p4 gamma;
  // no height depends on theta.
  CHECK(J2.nnz() == 5);
  CHECK(J3.nnz() == 8);
  CHECK(J4.nnz() == 11);
  CHECK(J4.sparsity().find(2, 3) < 0);
  const Function f("J", {{"q", qs}}, {{"J2", J2}, {"J3", J3}, {"J4", J4}});

  rmpc::testing::RandomExpr rnd(7, qs);
  for (int trial = 0; trial < 20; ++trial) {
    const auto x = rnd.point(4, -3.2, 3.2);
    const double a = x[0], b = x[1], c = x[2], ct = std::cos(x[3]), st = std::sin(x[3]);
    // p2 = (-l1 sa ct, -l1 sa st, l1 ca); p3 = p2 + (l2 cb ct, l2 cb st, l2 sb);
    // p4 = p3 + (l3 sg ct, l3 sg st, -l3 cg). Horizontal reach r_k times (ct, st).
    const double r2 = -L.l1 * std::sin(a), r3 = r2 + L.l2 * std::cos(b),
                 r4 = r3 + L.l3 * std::sin(c);
    Eigen::Matrix<double, 3, 4> d2, d3, d4;
    d2 << -L.l1 * std::cos(a) * ct, 0, 0, -r2 * st,  //
        -L.l1 * std::cos(a) * st, 0, 0, r2 * ct,     //
        -L.l1 * std::sin(a), 0, 0, 0;
    d3 = d2;
    d3.col(1) << -L.l2 * std::sin(b) * ct, -L.l2 * std::sin(b) * st, L.l2 * std::cos(b);
    d3.col(3) << -r3 * st, r3 * ct, 0;
    d4 = d3;
    d4.col(2) << L.l3 * std::cos(c) * ct, L.l3 * std::cos(c) * st, L.l3 * std::sin(c);
    d4.col(3) << -r4 * st, r4 * ct, 0;

    const auto r = f({x});
    CHECK((dense(J2.sparsity(), r[0]) - d2).cwiseAbs().maxCoeff() <= kExactTol);
    CHECK((dense(J3.sparsity(), r[1]) - d3).cwiseAbs().maxCoeff() <= kExactTol);
    CHECK((dense(J4.sparsity(), r[2]) - d4).cwiseAbs().maxCoeff() <= kExactTol);
  }
}

TEST_CASE("the cheap gradient bound: a gradient costs at most 4 evaluations") {
  SECTION("arm tracking cost on rollouts") {
    for (int n : {5, 20, 60}) {
      const auto ss = single_shooting_cost(n);
      const double rs = gradient_cost_ratio(ss.f, ss.vars, ss.target);
      const auto ms = rmpc::testing::multiple_shooting_rollout(n);
      const double rm = gradient_cost_ratio(ms.f, ms.w, ms.p);
      WARN("N = " << n << ": gradient/function operations " << rs << " (single shooting), " << rm
                  << " (multiple shooting)");
      CHECK(rs <= 4.0);
      CHECK(rm <= 4.0);
    }
  }
  SECTION("random expressions") {
    const auto x = cg::to_std(cg::symbols("x", 4));
    double worst = 0, total = 0;
    int count = 0;
    for (int seed = 0; seed < 200; ++seed) {
      rmpc::testing::RandomExpr gen(static_cast<std::uint32_t>(5000 + seed), x);
      const Expr f = gen(6);
      if (f.arity() == 0) continue;  // a leaf costs nothing
      const double ratio = gradient_cost_ratio(f, x, {});
      INFO("seed " << seed << ": ratio " << ratio);
      CHECK(ratio <= 4.0);
      worst = std::max(worst, ratio);
      total += ratio;
      ++count;
    }
    WARN("random expressions: gradient/function operations, mean " << total / count << ", worst "
                                                                   << worst);
  }
}

TEST_CASE("sparse Jacobians and Hessians scale with their nonzeros") {
  SECTION("multiple-shooting constraints: nonzeros grow linearly with the horizon") {
    int jac_nnz[2], hess_nnz[2], k = 0;
    for (int n : {50, 200}) {
      const auto ms = rmpc::testing::multiple_shooting_rollout(n);
      const ExprMatrix J = jacobian(ms.g, ms.w);
      CHECK(J.rows() == 6 * n);
      CHECK(J.cols() == 8 * n);
      // Per stage: 3 per defect row (x_{k+1}, x_k, u_k; x_0 is a parameter), the reach on the 4
      // joints, the height on 3 (not theta).
      CHECK(J.nnz() == 19 * n - 4);
      const auto lambda = cg::to_std(cg::symbols("lambda", 6 * n));
      const ExprMatrix H = lagrangian_hessian(ms.f, ms.g, ms.w, Expr::symbol("sigma"), lambda);
      CHECK(H.sparsity().is_lower_triangular());
      jac_nnz[k] = J.nnz();
      hess_nnz[k] = H.nnz();
      ++k;
    }
    const double jr = static_cast<double>(jac_nnz[1]) / jac_nnz[0];
    const double hr = static_cast<double>(hess_nnz[1]) / hess_nnz[0];
    WARN("nnz N=50 -> N=200: Jacobian " << jac_nnz[0] << " -> " << jac_nnz[1] << " (x" << jr
                                        << "), Hessian " << hess_nnz[0] << " -> " << hess_nnz[1]
                                        << " (x" << hr << ")");
    CHECK(jr == Approx(4.0).epsilon(0.02));
    CHECK(hr == Approx(4.0).epsilon(0.02));
  }
  SECTION("20000 variables with a diagonal Jacobian and Hessian") {
    // Dense work (rows x columns = 4e8) would not finish within the test's time.
    constexpr int n = 20000;
    const auto x = cg::to_std(cg::symbols("x", n));
    std::vector<Expr> f;
    Expr sum = 0.0;
    for (const Expr& xi : x) {
      f.push_back(xi * sin(xi));
      sum += exp(xi);
    }
    const ExprMatrix J = jacobian(f, x);
    CHECK(J.nnz() == n);
    CHECK(J.sparsity().find(n - 1, n - 1) == n - 1);
    const ExprMatrix H = lagrangian_hessian(sum, {}, x, 1.0, {});
    CHECK(H.nnz() == n);
    CHECK(H.nonzeros()[123].is(exp(x[123])));
  }
}

TEST_CASE("structural zeros are not stored") {
  const auto x = cg::to_std(cg::symbols("x", 3));
  const ExprMatrix J = jacobian({x[0] * x[1], x[2]}, x);
  CHECK(J.nnz() == 3);
  using RC = std::vector<std::pair<int, int>>;
  CHECK(J.sparsity().triplets() == RC{{0, 0}, {0, 1}, {1, 2}});
  CHECK(J(0, 0).is(x[1]));
  CHECK(J(0, 1).is(x[0]));
  CHECK(J(1, 2).is_one());
  // A variable as a row of its own, twice.
  const ExprMatrix Jx = jacobian({x[1], x[1]}, x);
  CHECK(Jx.sparsity().triplets() == RC{{0, 1}, {1, 1}});
  CHECK((Jx.nonzeros()[0].is_one() && Jx.nonzeros()[1].is_one()));

  // Contributions that cancel exactly leave no entry: d/dx0 of (x0 + x1) - x0 is 1 - 1.
  const ExprMatrix Jc = jacobian({(x[0] + x[1]) - x[0]}, x);
  CHECK(Jc.nnz() == 1);
  CHECK(Jc.sparsity().find(0, 1) == 0);

  // Hessians: a product has only its mixed term, a linear function none.
  CHECK(lagrangian_hessian(x[0] * x[1], {}, x, 1.0, {}).sparsity().triplets() == RC{{1, 0}});
  CHECK(lagrangian_hessian(2.0 * x[0] - x[2], {x[1]}, x, 1.0, {Expr(3.0)}).nnz() == 0);
  // Zero seeds and unused variables give exact zeros.
  CHECK(gradient(x[0] * x[1], x)[2].is_zero());
  CHECK(forward({sin(x[0])}, x, {0.0, 1.0, 1.0})[0].is_zero());
  CHECK(reverse({sin(x[0]), x[1]}, x, {0.0, 1.0})[0].is_zero());
}

TEST_CASE("misuse is reported with std::invalid_argument naming the offender") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  const Expr f = sin(x) * y;
  SECTION("a variable that is not a symbol") {
    CHECK_THAT(invalid_argument_message([&] {
                 gradient(f, {x, x + 1});
               }),
               Contains("x[1]") && Contains("(x+1)"));
    CHECK_THAT(invalid_argument_message([&] { jacobian({f}, {y / 2.0}); }), Contains("(y/2)"));
    CHECK_THAT(invalid_argument_message([&] { forward({f}, {Expr(1.0)}, {Expr(1.0)}); }),
               Contains("'1'"));
    CHECK_THAT(invalid_argument_message([&] { lagrangian_hessian(f, {}, {sin(y)}, 1.0, {}); }),
               Contains("sin(y)"));
  }
  SECTION("a variable given twice") {
    CHECK_THAT(invalid_argument_message([&] {
                 gradient(f, {x, y, x});
               }),
               Contains("'x'") && Contains("twice"));
    CHECK_THAT(invalid_argument_message([&] { jacobian({f}, {y, y}); }), Contains("'y'"));
    CHECK_THAT(invalid_argument_message([&] {
                 lagrangian_hessian(f, {}, {y, y}, 1.0, {});
               }),
               Contains("'y'"));
  }
  SECTION("seeds of the wrong size") {
    CHECK_THAT(invalid_argument_message([&] {
                 forward({f}, {x, y}, {1.0});
               }),
               Contains("dx") && Contains("1 elements, expected 2"));
    CHECK_THAT(invalid_argument_message([&] {
                 reverse({f, x}, {x, y}, {1.0});
               }),
               Contains("adj_f") && Contains("1 elements, expected 2"));
    CHECK_THAT(invalid_argument_message([&] {
                 lagrangian_hessian(f, {x, y}, {x, y}, 1.0, {y});
               }),
               Contains("lambda"));
  }
}
