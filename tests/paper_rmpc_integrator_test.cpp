// paper_rmpc with RK4 dynamics (rmpc-codegen --integrator rk4): the same constraints as Euler to
// rounding, since RK4 of x' = u with u held is exact like Euler.
#include <catch2/catch.hpp>

#include <random>

#include "rmpc/codegen/function.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/nlp/paper_rmpc.h"

TEST_CASE("RK4 and Euler dynamics constraints agree to rounding") {
  const auto arm = rmpc::config::load_arm_config(std::string(RMPC_SOURCE_DIR) +
                                                 "/examples/arms/default-arm.toml");
  auto o = arm.rmpc_options(5);
  const auto euler = rmpc::nlp::paper_rmpc(o);
  o.integrator = rmpc::model::Integrator::kRk4;
  const auto rk4 = rmpc::nlp::paper_rmpc(o);
  REQUIRE(rk4.n_g() == euler.n_g());
  const rmpc::codegen::Function fe("g", {{"w", euler.w}, {"p", euler.p}}, {{"g", euler.g}});
  const rmpc::codegen::Function fr("g", {{"w", rk4.w}, {"p", rk4.p}}, {{"g", rk4.g}});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<double> w(static_cast<std::size_t>(euler.n_w())),
      p(static_cast<std::size_t>(euler.n_p()));
  for (int trial = 0; trial < 5; ++trial) {
    for (double& v : w) v = d(rng);
    for (double& v : p) v = d(rng);
    const auto ge = fe({w, p})[0], gr = fr({w, p})[0];
    for (std::size_t i = 0; i < ge.size(); ++i)
      CHECK(gr[i] == Approx(ge[i]).margin(1e-14).epsilon(0));
  }
  // Not the same graph twice: RK4's stages are there, and only rounding tells them apart.
  CHECK(fr.n_operations() > fe.n_operations());
}
