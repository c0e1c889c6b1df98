// Scaling of the symbolic pipeline on the multiple-shooting Euler rollout of the 4-joint arm:
// for each horizon N, the time to build the gradient, the constraint Jacobian and the
// Lagrangian Hessian, the size of the resulting Function and the time to emit it as C.
// Every stage should grow linearly in N, so the per-N columns should stay roughly flat.
//
// Usage: codegen_benchmark [N ...]   (default 10 20 40 80 160 320)
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "casadi_reference.h"
#include "chain_rollout.h"
#include "rmpc/codegen/code_generator.h"
#include "rmpc/codegen/differentiation.h"
#include "rmpc/codegen/function.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/nlp/formulation.h"
#include "rmpc/nlp/package_source.h"

namespace {

using rmpc::codegen::CodeGenerator;
using rmpc::codegen::CodeGenOptions;
using rmpc::codegen::Expr;
using rmpc::codegen::ExprMatrix;
using rmpc::codegen::Function;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Best of `reps` runs of make(); the result of the last run is kept, the others are destroyed
// outside the timed region (so that each run builds its nodes afresh instead of finding them in
// the hash-consing table).
template <class Make>
auto best_of(int reps, double& best, Make&& make) {
  best = std::numeric_limits<double>::infinity();
  for (int r = 0;; ++r) {
    const auto t0 = Clock::now();
    auto result = make();
    best = std::min(best, seconds_since(t0));
    if (r + 1 >= reps) return result;
  }
}

// Distinct nodes reachable from the roots, leaves included.
std::size_t count_nodes(const std::vector<Expr>& roots) {
  std::unordered_set<const void*> seen;
  std::vector<Expr> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const Expr e = stack.back();
    stack.pop_back();
    if (!seen.insert(e.node()).second) continue;
    for (int i = 0; i < e.arity(); ++i) stack.push_back(e.dep(i));
  }
  return seen.size();
}

struct Row {
  int n = 0;
  std::size_t nodes = 0;  // distinct nodes of f and g
  int ops_fg = 0;         // operations of Function(f, g)
  double t_model = 0, t_grad = 0, t_jac = 0, t_hess = 0, t_function = 0, t_emit = 0;
  int ops = 0;  // operations of the Function holding f, grad, g, jac, hess
  int work = 0;
  int nnz_jac = 0, nnz_hess = 0;
  std::size_t source_bytes = 0;
};

Row measure(int n) {
  const int reps = n <= 40 ? 5 : n <= 160 ? 3 : 2;
  Row row;
  row.n = n;
  const auto ms =
      best_of(reps, row.t_model, [&] { return rmpc::testing::multiple_shooting_rollout(n); });
  std::vector<Expr> fg{ms.f};
  fg.insert(fg.end(), ms.g.begin(), ms.g.end());
  row.nodes = count_nodes(fg);
  row.ops_fg =
      Function("fg", {{"w", ms.w}, {"p", ms.p}}, {{"f", ms.f}, {"g", ms.g}}).n_operations();

  const Expr sigma = Expr::symbol("sigma");
  const auto lambda_v = rmpc::codegen::symbols("lambda", static_cast<int>(ms.g.size()));
  const std::vector<Expr> lambda = rmpc::codegen::to_std(lambda_v);

  const auto grad = best_of(reps, row.t_grad, [&] { return rmpc::codegen::gradient(ms.f, ms.w); });
  const ExprMatrix jac =
      best_of(reps, row.t_jac, [&] { return rmpc::codegen::jacobian(ms.g, ms.w); });
  const ExprMatrix hess = best_of(reps, row.t_hess, [&] {
    return rmpc::codegen::lagrangian_hessian(ms.f, ms.g, ms.w, sigma, lambda);
  });
  row.nnz_jac = jac.nnz();
  row.nnz_hess = hess.nnz();

  const Function nlp = best_of(reps, row.t_function, [&] {
    return Function("nlp", {{"w", ms.w}, {"p", ms.p}, {"sigma", {sigma}}, {"lambda", lambda}},
                    {{"f", ms.f}, {"grad_f", grad}, {"g", ms.g}, {"jac_g", jac}, {"hess_l", hess}});
  });
  row.ops = nlp.n_operations();
  row.work = nlp.work_size();

  CodeGenerator gen("nlp", CodeGenOptions{"bench_", CodeGenOptions::Real::kDouble, {}});
  gen.add(nlp);
  const auto text = best_of(reps, row.t_emit, [&] { return gen.header() + gen.source(); });
  row.source_bytes = text.size();
  return row;
}

std::string ms(double s) {
  return fmt::format("{:.2f}", s * 1e3);
}
std::string us(double s) {
  return fmt::format("{:.1f}", s * 1e6);
}

}  // namespace

// The reference problem paper-rmpc for the default arm at N = 20: the operations emitted per
// function beside the instruction counts of CasADi 3.7.2's SX CodeGenerator for the same NLP.
void print_reference_problem_operations() {
  const auto arm = rmpc::config::load_arm_config(RMPC_DEFAULT_ARM);
  const auto package = rmpc::nlp::solver_package(
      rmpc::nlp::make_nlp(rmpc::nlp::Formulation::kPaperRmpc, arm.rmpc_options(20)), "ops", {});
  fmt::print(
      "\npaper-rmpc, default arm, N = 20: what is emitted per function against CasADi 3.7.2's SX "
      "instructions for the same NLP (target: no more). CasADi counts its input, output and "
      "constant instructions too; 'with writes' adds the output stores to the operations.\n\n"
      "| function | operations | with writes | CasADi | ratio |\n|---|---:|---:|---:|---:|\n");
  for (const auto& r : rmpc::bench::kCasadiReference)
    for (const Function& f : package.functions())
      if (f.name() == r.function) {
        const auto with_writes = static_cast<int>(f.algorithm().instructions.size());
        fmt::print("| {} | {} | {} | {} | {:.2f} |\n", r.function, f.n_operations(), with_writes,
                   r.instructions, static_cast<double>(with_writes) / r.instructions);
      }
}

int main(int argc, char** argv) {
  std::vector<int> horizons;
  for (int i = 1; i < argc; ++i) horizons.push_back(std::atoi(argv[i]));
  if (horizons.empty()) horizons = {10, 20, 40, 80, 160, 320};

  const auto t0 = Clock::now();
  std::vector<Row> rows;
  rows.reserve(horizons.size());
  for (int n : horizons) rows.push_back(measure(n));

  fmt::print(
      "Multiple-shooting Euler rollout of the 4-joint arm (8N variables, 6N constraints).\n"
      "Times in ms, best of a few runs; ops = operations of the Function holding f, grad_f, g,\n"
      "jac_g and hess_l; emit = CodeGenerator header() + source().\n\n");
  fmt::print(
      "| N | nodes(f,g) | ops(f,g) | model ms | grad ms | jac ms | hess ms | Function ms | ops | "
      "work | emit ms | C bytes | nnz jac | nnz hess |\n");
  fmt::print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    fmt::print("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.n,
               r.nodes, r.ops_fg, ms(r.t_model), ms(r.t_grad), ms(r.t_jac), ms(r.t_hess),
               ms(r.t_function), r.ops, r.work, ms(r.t_emit), r.source_bytes, r.nnz_jac,
               r.nnz_hess);

  fmt::print(
      "\nPer stage of the horizon (divided by N): linear growth keeps these columns flat.\n\n");
  fmt::print(
      "| N | nodes/N | ops/N | grad us/N | jac us/N | hess us/N | Function us/N | emit us/N | "
      "work/N | nnz jac/N | nnz hess/N |\n");
  fmt::print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    const double n = r.n;
    fmt::print("| {} | {:.1f} | {:.1f} | {} | {} | {} | {} | {} | {:.2f} | {:.1f} | {:.1f} |\n",
               r.n, static_cast<double>(r.nodes) / n, r.ops / n, us(r.t_grad / n), us(r.t_jac / n),
               us(r.t_hess / n), us(r.t_function / n), us(r.t_emit / n), r.work / n, r.nnz_jac / n,
               r.nnz_hess / n);
  }
  print_reference_problem_operations();
  fmt::print("\nTotal benchmark time: {:.1f} s\n", seconds_since(t0));
  return 0;
}
