// Test and benchmark fixtures: N-step Euler rollouts of the 4-joint arm, built symbolically.
#pragma once

#include <vector>

#include "rmpc/codegen/differentiation.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/model/arm_kinematics.h"

namespace rmpc::testing {

// Single shooting: inputs x0 (4) and u (4N); output p, the end effector after each step (3N).
inline codegen::Function single_shooting_rollout(int n, double dt = 0.1) {
  using codegen::Expr;
  const auto x0 = codegen::symbols("x0", 4);
  const auto u = codegen::symbols("u", 4 * n);
  model::Joints<Expr> x = x0;
  std::vector<Expr> p;
  for (int k = 0; k < n; ++k) {
    x = model::euler_step<Expr>(x, u.segment<4>(Eigen::Index{4} * k), dt);
    const auto p4 = model::end_effector<Expr>(model::LinkLengths{}, x);
    p.insert(p.end(), p4.begin(), p4.end());
  }
  return codegen::Function("rollout", {{"x0", codegen::to_std(x0)}, {"u", codegen::to_std(u)}},
                           {{"p", p}});
}

// Multiple shooting, shaped like the reference NLP: variables w = (u_k, x_{k+1}) stage by stage
// (8N), parameters x0 (4) and a target point (3). f tracks the target with a small input
// penalty; g stacks per stage the dynamics defect (4), the squared horizontal reach and the
// height of the end effector.
struct MultipleShootingRollout {
  std::vector<codegen::Expr> w, p;
  codegen::Expr f;
  std::vector<codegen::Expr> g;
};

inline MultipleShootingRollout multiple_shooting_rollout(int n, double dt = 0.1) {
  using codegen::Expr;
  MultipleShootingRollout r;
  const auto x0 = codegen::symbols("x0", 4);
  const auto target = codegen::symbols("target", 3);
  r.p = codegen::to_std(x0);
  for (int i = 0; i < 3; ++i) r.p.push_back(target[i]);
  model::Joints<Expr> x = x0;
  r.f = 0.0;
  for (int k = 0; k < n; ++k) {
    // std::string(1, c) += ...: "u" + std::to_string(k) trips GCC 12's -Wrestrict false
    // positive (PR 105329) at -O2.
    const auto u = codegen::symbols(std::string(1, 'u') += std::to_string(k), 4);
    const auto xn = codegen::symbols(std::string(1, 'x') += std::to_string(k + 1), 4);
    for (int i = 0; i < 4; ++i) r.w.push_back(u[i]);
    for (int i = 0; i < 4; ++i) r.w.push_back(xn[i]);
    const model::Joints<Expr> defect = xn - model::euler_step<Expr>(x, u, dt);
    const auto p4 = model::end_effector<Expr>(model::LinkLengths{}, model::Joints<Expr>(xn));
    r.f += (p4 - target).squaredNorm() + 0.1 * u.squaredNorm();
    for (int i = 0; i < 4; ++i) r.g.push_back(defect[i]);
    r.g.push_back(codegen::sqr(p4[0]) + codegen::sqr(p4[1]));
    r.g.push_back(p4[2]);
    x = xn;
  }
  return r;
}

}  // namespace rmpc::testing
