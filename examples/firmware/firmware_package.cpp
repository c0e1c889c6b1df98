// firmware-package: generates the "firmware kinematics" C package of the firmware example from
// an arm file: the arm's points, the tightened constraint residuals of the reference problem at
// a state, and the safety check of Algorithm 1, as symbolic Functions emitted by CodeGenerator.
//   firmware-package --config FILE --out DIR [--real double|float]
// writes DIR/firmware_kinematics.c and .h, C prefix fw_. Exit codes: 0 written, 1 bad input or
// output, 2 bad command line.
#include <fmt/format.h>

#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/codegen/code_generator.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/feasible_set.h"

namespace {

using rmpc::codegen::Expr;
using rmpc::codegen::Function;
using rmpc::codegen::to_std;

constexpr int kPredictionSteps = 20;  // N_p of Algorithm 1

std::vector<Expr> column(const std::string& name, int n) {
  return to_std(rmpc::codegen::symbols(name, n));
}

rmpc::model::Joints<Expr> joints(const std::vector<Expr>& x) {
  rmpc::model::Joints<Expr> j;
  j << x[0], x[1], x[2], x[3];
  return j;
}

// arm_points(x) -> p2, p3, p4: eqs. (1)-(3).
Function arm_points(const rmpc::model::LinkLengths& links) {
  const auto x = column("x", 4);
  const auto p = rmpc::model::arm_points<Expr>(links, joints(x));
  return Function("arm_points", {{"x", x}},
                  {{"p2", to_std(p.p2)}, {"p3", to_std(p.p3)}, {"p4", to_std(p.p4)}});
}

// constraints(x, R_eff, z_req) -> reach, floor, ceiling: the tightened residuals of one stage
// of the reference problem at the state x (<= 0 when satisfied; the floor without slack).
Function constraints(const rmpc::model::LinkLengths& links, double ceiling) {
  const auto x = column("x", 4);
  const Expr r_eff = Expr::symbol("R_eff");
  const Expr z_req = Expr::symbol("z_req");
  const auto p4 = rmpc::model::end_effector<Expr>(links, joints(x));
  return Function("constraints", {{"x", x}, {"R_eff", {r_eff}}, {"z_req", {z_req}}},
                  {{"reach", rmpc::model::reach_residual<Expr>(p4, r_eff)},
                   {"floor", rmpc::model::floor_residual<Expr>(p4, z_req)},
                   {"ceiling", rmpc::model::ceiling_residual<Expr>(p4, ceiling)}});
}

// safety(p4, p_obj, v_obj, age, trigger) -> d, d_min, switch: Algorithm 1's check. The object
// measured at p_obj with velocity v_obj, age seconds ago, is predicted to
// p_hat(t + i dt) = p_obj + v_obj (age + i dt), i = 1 .. N_p; d_i is its horizontal distance
// from the end effector p4, d_min the least, and switch is 1 when d_min < trigger, else 0.
Function safety(double dt) {
  const auto p4 = column("p4", 3);
  const auto p_obj = column("p_obj", 3);
  const auto v_obj = column("v_obj", 3);
  const Expr age = Expr::symbol("age");
  const Expr trigger = Expr::symbol("trigger");
  std::vector<Expr> d;
  Expr d_min;
  for (int i = 1; i <= kPredictionSteps; ++i) {
    const Expr tau = age + i * dt;
    const Expr dx = p_obj[0] + v_obj[0] * tau - p4[0];
    const Expr dy = p_obj[1] + v_obj[1] * tau - p4[1];
    d.push_back(sqrt(dx * dx + dy * dy));
    d_min = i == 1 ? d.back() : fmin(d_min, d.back());
  }
  const Expr decision = if_else(d_min < trigger, Expr(1.0), Expr(0.0));
  return Function(
      "safety",
      {{"p4", p4}, {"p_obj", p_obj}, {"v_obj", v_obj}, {"age", {age}}, {"trigger", {trigger}}},
      {{"d", d}, {"d_min", d_min}, {"switch", decision}});
}

constexpr const char* kUsage =
    "usage: firmware-package --config FILE --out DIR [--real double|float]\n";

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path config, out;
  std::string real = "double";
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (i + 1 >= argc) {
      fmt::print(stderr, "firmware-package: {} needs a value\n{}", flag, kUsage);
      return 2;
    }
    if (flag == "--config") {
      config = argv[++i];
    } else if (flag == "--out") {
      out = argv[++i];
    } else if (flag == "--real") {
      real = argv[++i];
    } else {
      fmt::print(stderr, "firmware-package: unknown argument '{}'\n{}", flag, kUsage);
      return 2;
    }
  }
  if (config.empty() || out.empty() || (real != "double" && real != "float")) {
    fmt::print(stderr, "{}", kUsage);
    return 2;
  }
  try {
    const rmpc::config::ArmConfig arm = rmpc::config::load_arm_config(config);
    rmpc::codegen::CodeGenOptions options;
    options.prefix = "fw_";
    options.real = real == "float" ? rmpc::codegen::CodeGenOptions::Real::kFloat
                                   : rmpc::codegen::CodeGenOptions::Real::kDouble;
    options.note = {fmt::format("Made by: firmware-package --config {} --real {}",
                                config.filename().string(), real),
                    fmt::format("Arm '{}'; safety check over N_p = {} steps of {} s.", arm.name,
                                kPredictionSteps, arm.dt)};
    rmpc::codegen::CodeGenerator cg("firmware_kinematics", options);
    cg.add(arm_points(arm.links));
    cg.add(constraints(arm.links, arm.z_max));
    cg.add(safety(arm.dt));
    cg.add_define("N_PREDICT", kPredictionSteps, "N_p, the steps of the safety check");
    cg.write(out);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "firmware-package: {}\n", e.what());
    return 1;
  }
}
