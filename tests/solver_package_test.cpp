// The checked-in package of the reference problem: its dimensions, its derivatives against
// finite differences, and its agreement with the symbolic problem it was generated from.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "default_arm_n20.h"
#include "package_eval.h"
#include "reference_instances.h"
#include "rmpc/codegen/function.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/nlp/package_source.h"
#include "rmpc/nlp/paper_rmpc.h"
#include "rmpc/nlp/whole_arm_rmpc.h"
#include "rmpc/solver/solver_package.h"

namespace {

using rmpc::solver::SolverPackage;
using rmpc_test::eval;

const SolverPackage& package() {
  static const SolverPackage p = RMPC_SOLVER_PACKAGE(default_arm_n20_);
  return p;
}

// A random point inside the variable bounds (unbounded slacks drawn from [0, 2]).
std::vector<double> random_w(std::mt19937& rng) {
  const auto& pkg = package();
  std::vector<double> w(static_cast<std::size_t>(pkg.n_w()));
  for (int i = 0; i < pkg.n_w(); ++i) {
    const double lo = pkg.lbw()[i], hi = std::isinf(pkg.ubw()[i]) ? lo + 2.0 : pkg.ubw()[i];
    w[static_cast<std::size_t>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return w;
}

}  // namespace

TEST_CASE("the reference problem has the spec's dimensions and sparsity") {
  const auto& pkg = package();
  CHECK(pkg.n_w() == 12 * 20);
  CHECK(pkg.n_g() == 13 * 20);
  CHECK(pkg.n_p() == 20 + 6);
  CHECK(pkg.horizon() == 20);
  // 696 + 200 with Ipopt's own diagonal and slack entries make the 1,756 triplets of its
  // augmented system that an independent implementation of the same NLP reports.
  CHECK(pkg.jac_g().nnz() == 696);
  CHECK(pkg.hess_l().nnz() == 200);
  CHECK(pkg.p_block("x0").offset == 0);
  CHECK(pkg.p_block("theta_ref").offset == 4);
  CHECK(pkg.p_block("z_req").at(19) == 24);
  CHECK(pkg.p_block("R_eff").offset == 25);
  // Bounds in the spec's order: u, s, eps, x per stage.
  CHECK(pkg.lbw()[0] == -0.8);
  CHECK(pkg.ubw()[3] == 1.0);
  CHECK(pkg.lbw()[4] == 0.0);
  CHECK(std::isinf(pkg.ubw()[4]));
  CHECK(pkg.ubw()[7] == 3.0);
  CHECK(pkg.lbw()[8] == -1.0);
  CHECK(pkg.ubw()[11] == Approx(M_PI).margin(1e-15));
  CHECK(pkg.lbg()[0] == 0.0);
  CHECK(pkg.ubg()[0] == 0.0);
  CHECK(std::isinf(pkg.lbg()[4]));
  CHECK(pkg.lbg()[11] == 0.0);
  CHECK(std::isinf(pkg.ubg()[11]));
}

TEST_CASE("SolverPackage looks up w, g and p blocks by name, as the header's macros place them") {
  const auto& pkg = package();
  const rmpc::solver::LayoutBlock& u = pkg.w_block("u");
  CHECK(u.per_stage());
  CHECK(u.size == DEFAULT_ARM_N20_W_U_SIZE);
  CHECK(u.stages == 20);
  for (int k : {0, 7, 19}) {
    CHECK(u.at(k) == DEFAULT_ARM_N20_W_U(k));
    CHECK(pkg.w_block("x").at(k, 3) == DEFAULT_ARM_N20_W_X(k) + 3);
    CHECK(pkg.g_block("floor").at(k) == DEFAULT_ARM_N20_G_FLOOR(k));
    CHECK(pkg.p_block("z_req").at(k) == DEFAULT_ARM_N20_P_Z_REQ(k));
  }
  CHECK(pkg.w_block("x").at(0) == 8);  // x_1 after u_0, s_0 and eps_0 (the spec's order)
  const rmpc::solver::LayoutBlock& x0 = pkg.p_block("x0");
  CHECK_FALSE(x0.per_stage());
  CHECK(x0.at(0, 3) == DEFAULT_ARM_N20_P_X0 + 3);
  CHECK(pkg.p_block("R_eff").at(0) == DEFAULT_ARM_N20_P_R_EFF);
  // The blocks cover each vector: their sizes add up to its length.
  for (const auto* blocks : {&pkg.w_blocks(), &pkg.g_blocks(), &pkg.p_blocks()}) {
    int n = 0;
    for (const auto& b : *blocks) n += b.size * b.stages;
    const int length = blocks == &pkg.w_blocks()   ? pkg.n_w()
                       : blocks == &pkg.g_blocks() ? pkg.n_g()
                                                   : pkg.n_p();
    CHECK(n == length);
  }
  // An unknown name, or an index outside a block, is named with the package and what it has.
  CHECK_THROWS_WITH(pkg.w_block("nope"),
                    Catch::Contains("solver package 'default_arm_n20_' has no w block 'nope'") &&
                        Catch::Contains("u, s, eps, x"));
  CHECK_THROWS_WITH(pkg.p_block("R_in"), Catch::Contains("no p block 'R_in'"));
  CHECK_THROWS_WITH(pkg.g_block("u"), Catch::Contains("no g block 'u'"));
  CHECK_THROWS_AS(pkg.p_block("nope"), std::out_of_range);
  CHECK_THROWS_WITH(u.at(20), Catch::Contains("w block 'u': stage 20 is outside 0 .. 19"));
  CHECK_THROWS_WITH(u.at(0, 4), Catch::Contains("element 4 is outside 0 .. 3"));
  CHECK_THROWS_WITH(x0.at(1), Catch::Contains("stage 1 is outside 0 .. 0"));
}

TEST_CASE("a package whose layout table reaches outside its vector is refused, naming the block") {
  rmpc::solver::PackageSymbols s = {RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_n20_, f),
                                    RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_n20_, grad_f),
                                    RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_n20_, g),
                                    RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_n20_, jac_g),
                                    RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_n20_, hess_l),
                                    RMPC_SOLVER_PACKAGE_FUNCTION(default_arm_n20_, w0),
                                    default_arm_n20_lbw,
                                    default_arm_n20_ubw,
                                    default_arm_n20_lbg,
                                    default_arm_n20_ubg,
                                    default_arm_n20_dims,
                                    default_arm_n20_w_block_names,
                                    default_arm_n20_w_blocks,
                                    default_arm_n20_g_block_names,
                                    default_arm_n20_g_blocks,
                                    default_arm_n20_p_block_names,
                                    default_arm_n20_p_blocks};
  std::vector<int> w_blocks(default_arm_n20_w_blocks,
                            default_arm_n20_w_blocks + DEFAULT_ARM_N20_W_BLOCKS_SIZE);
  w_blocks[9 + 2] = 5;  // x: 5 values per stage, past the end of w at the last stage
  s.w_blocks = w_blocks.data();
  CHECK_THROWS_WITH(SolverPackage("bad", s),
                    Catch::Contains("solver package 'bad': w block 'x' lies outside w"));
  s.w_blocks = nullptr;
  CHECK_THROWS_WITH(SolverPackage("bad", s), Catch::Contains("layout missing"));
}

TEST_CASE("a formulation's layout covers w, g and p once; one that does not is refused") {
  const auto arm = rmpc::config::load_arm_config(RMPC_SOURCE_DIR "/examples/arms/default-arm.toml");
  const auto whole = rmpc::nlp::whole_arm_rmpc(arm.rmpc_options(3));
  CHECK_NOTHROW(whole.check());
  CHECK(whole.g_layout.back().name == "theta");
  auto broken = rmpc::nlp::paper_rmpc(arm.rmpc_options(3));
  broken.w_layout[2].size = 2;  // eps over x's first element
  CHECK_THROWS_WITH(broken.check(), Catch::Contains("w layout: block 'x' overlaps another"));
  broken = rmpc::nlp::paper_rmpc(arm.rmpc_options(3));
  broken.p_layout.pop_back();  // R_eff in no block
  CHECK_THROWS_WITH(broken.check(), Catch::Contains("p layout: element 8 is in no block"));
  broken = rmpc::nlp::paper_rmpc(arm.rmpc_options(3));
  broken.g_layout[0].unit.clear();
  CHECK_THROWS_WITH(broken.check(), Catch::Contains("block 'dynamics' needs"));
}

TEST_CASE(
    "a formulation's problem is its stage instantiated; a stage that does not fit is refused") {
  using rmpc::codegen::Expr;
  const auto arm = rmpc::config::load_arm_config(RMPC_SOURCE_DIR "/examples/arms/default-arm.toml");
  for (const auto& nlp : {rmpc::nlp::paper_rmpc(arm.rmpc_options(6)),
                          rmpc::nlp::whole_arm_rmpc(arm.rmpc_options(6))}) {
    INFO(nlp.name);
    REQUIRE(nlp.stage);
    const auto& st = *nlp.stage;
    const int k = 4, sw = nlp.stage_w, sg = nlp.stage_g;
    const auto w_at = [&](int i) { return nlp.w[static_cast<std::size_t>(i)]; };
    std::vector<Expr> x, w, q;
    for (int i = 0; i < 4; ++i) x.push_back(w_at(sw * (k - 1) + st.x_in_w + i));
    for (int i = 0; i < sw; ++i) w.push_back(w_at(sw * k + i));
    for (std::size_t i = 0; i < st.q_offset.size(); ++i) {
      const int at = st.q_offset[i] + st.q_stride[i] * k;
      q.push_back(nlp.p[static_cast<std::size_t>(at)]);
    }
    const auto out = st.equations.call({{Expr(k)}, x, w, q});
    REQUIRE(static_cast<int>(out[1].size()) == sg);
    for (int i = 0; i < sg; ++i)
      CHECK(out[1][static_cast<std::size_t>(i)].is(nlp.g[static_cast<std::size_t>(sg * k + i)]));
  }
  auto broken = rmpc::nlp::whole_arm_rmpc(arm.rmpc_options(3));
  broken.stage->q_offset.back() = broken.n_p() - 1;  // theta_hi_2 past the end of p
  CHECK_THROWS_WITH(broken.check(), Catch::Contains("stage: stage parameter 5 is outside p"));
  broken = rmpc::nlp::paper_rmpc(arm.rmpc_options(3));
  broken.stage->lbg.pop_back();
  CHECK_THROWS_WITH(broken.check(), Catch::Contains("bounds and initial guess"));
  broken.stage.reset();
  CHECK_THROWS_WITH(rmpc::nlp::solver_package_loop(broken, "pkg", {}),
                    Catch::Contains("'paper_rmpc' is not made of stages"));
}

TEST_CASE("the initial guess is the spec's: zero inputs, slacks and eps, x_k = x0") {
  const auto p = rmpc_test::reference_instance(7);
  const auto w0 = eval(package().w0(), {p.data()});
  for (int k = 0; k < 20; ++k)
    for (int i = 0; i < 12; ++i) {
      const int at = 12 * k + i;
      const double v = w0[static_cast<std::size_t>(at)];
      CHECK(v == (i < 8 ? 0.0 : p[static_cast<std::size_t>(i - 8)]));
    }
}

TEST_CASE("generated derivatives agree with central finite differences") {
  const auto& pkg = package();
  std::mt19937 rng(42);
  const double h = 1e-6, sigma = 0.7;
  for (int trial = 0; trial < 3; ++trial) {
    const auto p = rmpc_test::reference_instance(trial * 31);
    auto w = random_w(rng);
    std::vector<double> lambda(static_cast<std::size_t>(pkg.n_g()));
    for (auto& l : lambda) l = std::uniform_real_distribution<double>(-2, 2)(rng);
    const auto grad = eval(pkg.grad_f(), {w.data(), p.data()});
    const auto jac = eval(pkg.jac_g(), {w.data(), p.data()});
    const auto hess = eval(pkg.hess_l(), {w.data(), p.data(), &sigma, lambda.data()});
    // Gradient of the Lagrangian from the package itself, for the Hessian's differences.
    auto lagrangian_gradient = [&](const std::vector<double>& x) {
      auto gl = eval(pkg.grad_f(), {x.data(), p.data()});
      for (double& v : gl) v *= sigma;
      const auto j = eval(pkg.jac_g(), {x.data(), p.data()});
      const auto& J = pkg.jac_g();
      for (int c = 0; c < J.cols; ++c)
        for (int k = J.colind[c]; k < J.colind[c + 1]; ++k)
          gl[static_cast<std::size_t>(c)] +=
              j[static_cast<std::size_t>(k)] * lambda[static_cast<std::size_t>(J.row[k])];
      return gl;
    };
    for (int c = 0; c < pkg.n_w(); ++c) {
      auto wp = w, wm = w;
      wp[static_cast<std::size_t>(c)] += h;
      wm[static_cast<std::size_t>(c)] -= h;
      const double df =
          (eval(pkg.f(), {wp.data(), p.data()})[0] - eval(pkg.f(), {wm.data(), p.data()})[0]) /
          (2 * h);
      CHECK(grad[static_cast<std::size_t>(c)] == Approx(df).epsilon(1e-6).margin(1e-6));
      const auto gp = eval(pkg.g(), {wp.data(), p.data()}),
                 gm = eval(pkg.g(), {wm.data(), p.data()});
      const auto& J = pkg.jac_g();
      std::vector<double> column(static_cast<std::size_t>(pkg.n_g()), 0.0);
      for (int k = J.colind[c]; k < J.colind[c + 1]; ++k)
        column[static_cast<std::size_t>(J.row[k])] = jac[static_cast<std::size_t>(k)];
      for (int r = 0; r < pkg.n_g(); ++r)  // also checks that structural zeros are zero
        CHECK(column[static_cast<std::size_t>(r)] ==
              Approx((gp[static_cast<std::size_t>(r)] - gm[static_cast<std::size_t>(r)]) / (2 * h))
                  .epsilon(1e-6)
                  .margin(1e-6));
      const auto lp = lagrangian_gradient(wp), lm = lagrangian_gradient(wm);
      const auto& H = pkg.hess_l();
      std::vector<double> hcol(static_cast<std::size_t>(pkg.n_w()), 0.0);
      for (int k = H.colind[c]; k < H.colind[c + 1]; ++k)
        hcol[static_cast<std::size_t>(H.row[k])] = hess[static_cast<std::size_t>(k)];
      for (int r = c; r < pkg.n_w(); ++r)  // the lower triangle: rows >= column
        CHECK(hcol[static_cast<std::size_t>(r)] ==
              Approx((lp[static_cast<std::size_t>(r)] - lm[static_cast<std::size_t>(r)]) / (2 * h))
                  .epsilon(1e-5)
                  .margin(1e-6));
    }
  }
}

TEST_CASE("the generated C matches the symbolic problem it came from") {
  const auto arm = rmpc::config::load_arm_config(RMPC_SOURCE_DIR "/examples/arms/default-arm.toml");
  const auto nlp = rmpc::nlp::paper_rmpc(arm.rmpc_options(20));
  const rmpc::codegen::Function f("fg", {{"w", nlp.w}, {"p", nlp.p}}, {{"f", nlp.f}, {"g", nlp.g}});
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const auto p = rmpc_test::reference_instance(trial);
    const auto w = random_w(rng);
    const auto ref = f({w, p});
    CHECK(eval(package().f(), {w.data(), p.data()})[0] == Approx(ref[0][0]).epsilon(1e-12));
    const auto g = eval(package().g(), {w.data(), p.data()});
    for (std::size_t i = 0; i < g.size(); ++i)
      CHECK(g[i] == Approx(ref[1][i]).epsilon(1e-12).margin(1e-14));
  }
}
