// rmpc-actuator-codegen: generates the C of the continuous actuator models that rmpc::validate
// integrates with CVODE (rmpc/model/actuator_model.h), with their exact Jacobians and their Euler
// and RK4 discretisations over one sample. Arm-independent (the kinematics are evaluated in
// double), so it runs once at build time.
//   rmpc-actuator-codegen --out DIR
// writes DIR/actuator_models.c and .h, C prefix rmpc_act_. For each model M (zoh, lag, so):
//   M_rhs(x, u, p)       -> f (n), f_x (n x n), f_u (n x 4)
//   M_euler(x, u, p, dt) -> x_next (n), jac (n x (n + 4)): d x_next / d (x, u)
//   M_rk4(x, u, p, dt)   -> the same for RK4
// with p = (tau, omega, zeta, accel_max). Exit codes: 0 written, 1 write failure, 2 bad command
// line.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/codegen/code_generator.h"
#include "rmpc/codegen/differentiation.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/model/actuator_model.h"
#include "rmpc/model/discretisation.h"

namespace {

using rmpc::codegen::Expr;
using rmpc::codegen::Function;
using rmpc::codegen::to_std;
using rmpc::model::ActuatorModel;
using State = rmpc::model::StateVector<Expr>;

// The C name of a model: "so" for second-order.
std::string c_name(ActuatorModel m) {
  return m == ActuatorModel::kSecondOrder ? "so" : std::string(rmpc::model::actuator_name(m));
}

std::vector<Expr> concat(const std::vector<Expr>& a, const std::vector<Expr>& b) {
  std::vector<Expr> r = a;
  r.insert(r.end(), b.begin(), b.end());
  return r;
}

void add_model(rmpc::codegen::CodeGenerator& cg, ActuatorModel m) {
  const int n = rmpc::model::actuator_states(m);
  const State x = rmpc::codegen::symbols("x", n);
  const rmpc::model::Joints<Expr> u = rmpc::codegen::symbols("u", 4);
  const auto p_sym = rmpc::codegen::symbols("p", 4);
  const Expr dt = Expr::symbol("dt");
  const rmpc::model::ActuatorParameters<Expr> p{p_sym[0], p_sym[1], p_sym[2], p_sym[3]};
  const auto rhs = [&](const State& s, const rmpc::model::Joints<Expr>& v) {
    return rmpc::model::actuator_rhs<Expr>(m, s, v, p);
  };
  const std::vector<Expr> xs = to_std(x), us = to_std(u), ps = to_std(p_sym);
  const std::vector<Expr> f = to_std(rhs(x, u));
  const std::string name = c_name(m);
  cg.add(Function(name + "_rhs", {{"x", xs}, {"u", us}, {"p", ps}},
                  {{"f", f},
                   {"f_x", rmpc::codegen::jacobian(f, xs)},
                   {"f_u", rmpc::codegen::jacobian(f, us)}}));
  // dt is symbolic: the discretisations take the sample time at run time.
  const State euler = rmpc::model::euler_discretisation(rhs, x, u, dt);
  const State rk4 = rmpc::model::rk4_discretisation(rhs, x, u, dt);
  const std::vector<Expr> xu = concat(xs, us);
  for (const auto& [suffix, next] : {std::pair{"_euler", euler}, std::pair{"_rk4", rk4}}) {
    const std::vector<Expr> xn = to_std(next);
    cg.add(Function(name + suffix, {{"x", xs}, {"u", us}, {"p", ps}, {"dt", {dt}}},
                    {{"x_next", xn}, {"jac", rmpc::codegen::jacobian(xn, xu)}}));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      fmt::print(stderr, "rmpc-actuator-codegen: unknown or incomplete argument '{}'\n", flag);
      std::fputs("usage: rmpc-actuator-codegen --out DIR\n", stderr);
      return 2;
    }
  }
  if (out.empty()) {
    std::fputs("rmpc-actuator-codegen: --out is required\nusage: rmpc-actuator-codegen --out DIR\n",
               stderr);
    return 2;
  }
  try {
    rmpc::codegen::CodeGenOptions options;
    options.prefix = "rmpc_act_";
    options.note = {"Made by: rmpc-actuator-codegen (rmpc/model/actuator_model.h)"};
    rmpc::codegen::CodeGenerator cg("actuator_models", options);
    for (ActuatorModel m : rmpc::model::kActuatorModels) add_model(cg, m);
    cg.write(out);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rmpc-actuator-codegen: {}\n", e.what());
    return 1;
  } catch (...) {
    std::fputs("rmpc-actuator-codegen: failed with an unknown error\n", stderr);
    return 1;
  }
}
