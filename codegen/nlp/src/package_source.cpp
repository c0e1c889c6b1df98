#include "rmpc/nlp/package_source.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <stdexcept>

#include "rmpc/codegen/differentiation.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"

namespace rmpc::nlp {

using codegen::Expr;
using codegen::Function;

std::string package_name(const std::string& arm_name, int horizon) {
  std::string s = arm_name;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) c = '_';
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "arm_" + s;
  return s + "_n" + std::to_string(horizon);
}

namespace {

// A vector's blocks: a macro each for where it starts (of k for a per-stage block) and one for its
// size, with its meaning and unit, then the table <v>_block_names and <v>_blocks (offset, stride,
// size of each) for code that looks blocks up by name.
void add_layout(codegen::CodeGenerator& cg, const std::string& v, const std::vector<Block>& layout,
                int horizon) {
  std::vector<std::string> names;
  std::vector<int> table;
  for (const Block& b : layout) {
    const std::string macro = v + "_" + b.name;
    if (b.stride > 0)
      cg.add_indexed_define(
          macro, b.offset, b.stride,
          fmt::format("{} block {}, per stage k = 0 .. {}: {} ({}); {} value{}", v, b.name,
                      horizon - 1, b.meaning, b.unit, b.size, b.size == 1 ? "" : "s"));
    else
      cg.add_define(macro, b.offset,
                    fmt::format("{} block {}, once: {} ({}); {} value{}", v, b.name, b.meaning,
                                b.unit, b.size, b.size == 1 ? "" : "s"));
    cg.add_define(macro + "_size", b.size);
    names.push_back(b.name);
    table.insert(table.end(), {b.offset, b.stride, b.size});
  }
  cg.add_strings(v + "_block_names", names,
                 fmt::format("{}'s blocks by name, and their offset, stride and size in {}_blocks "
                             "(stride 0: held once; else stage k's at offset + stride k)",
                             v, v));
  cg.add_array(v + "_blocks", table);
}

void add_data(codegen::CodeGenerator& cg, const Nlp& nlp) {
  cg.add_define("n_w", nlp.n_w(), "decision variables");
  cg.add_define("n_g", nlp.n_g(), "constraints");
  cg.add_define("n_p", nlp.n_p(), "parameters");
  cg.add_define("horizon", nlp.horizon, "stages; w and g are stored stage by stage");
  cg.add_define("stage_w", nlp.stage_w, "variables per stage");
  cg.add_define("stage_g", nlp.stage_g, "constraints per stage");
  cg.add_array(
      "dims",
      std::vector<int>{nlp.n_w(), nlp.n_g(), nlp.n_p(), nlp.horizon, nlp.stage_w, nlp.stage_g,
                       static_cast<int>(nlp.w_layout.size()), static_cast<int>(nlp.g_layout.size()),
                       static_cast<int>(nlp.p_layout.size())},
      "n_w, n_g, n_p, horizon, stage_w, stage_g, blocks of w, of g and of p");
  cg.add_array("lbw", nlp.lbw, "variable bounds");
  cg.add_array("ubw", nlp.ubw);
  cg.add_array("lbg", nlp.lbg, "constraint bounds");
  cg.add_array("ubg", nlp.ubg);
  add_layout(cg, "w", nlp.w_layout, nlp.horizon);
  add_layout(cg, "g", nlp.g_layout, nlp.horizon);
  add_layout(cg, "p", nlp.p_layout, nlp.horizon);
}

}  // namespace

codegen::CodeGenerator solver_package(const Nlp& nlp, const std::string& basename,
                                      const codegen::CodeGenOptions& options) {
  nlp.check();
  const Expr sigma = Expr::symbol("sigma");
  const auto lambda = codegen::to_std(codegen::symbols("lambda", nlp.n_g()));
  const Function::Input w{"w", nlp.w}, p{"p", nlp.p};

  codegen::CodeGenerator cg(basename, options);
  cg.add(Function("f", {w, p}, {{"f", nlp.f}}));
  cg.add(Function("grad_f", {w, p}, {{"grad_f", codegen::gradient(nlp.f, nlp.w)}}));
  cg.add(Function("g", {w, p}, {{"g", nlp.g}}));
  cg.add(Function("jac_g", {w, p}, {{"jac_g", codegen::jacobian(nlp.g, nlp.w)}}));
  cg.add(Function("hess_l", {w, p, {"sigma", {sigma}}, {"lambda", lambda}},
                  {{"hess_l", codegen::lagrangian_hessian(nlp.f, nlp.g, nlp.w, sigma, lambda)}}));
  cg.add(Function("w0", {p}, {{"w0", nlp.w0}}));

  add_data(cg, nlp);
  return cg;
}

namespace {

// Where the stage-local nonzero (r, c) of a stage output lands at stage k: the global (row, col),
// or a negative entry to drop it.
using Place = std::function<std::pair<int, int>(int k, int r, int c)>;

// The scatter of StageLoop: the global nonzero of each stage nonzero at each stage (-1: dropped).
std::vector<std::vector<int>> scatter(const codegen::Function& stage, const std::string& name,
                                      const codegen::Sparsity& global, const Place& place,
                                      bool lower, int n) {
  const auto local = stage.sparsity_out(0).triplets();
  std::vector<std::vector<int>> idx(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (const auto& [r, c] : local) {
      auto [gr, gc] = place(k, r, c);
      int at = -1;
      if (gr >= 0 && gc >= 0) {
        if (lower && gr < gc) std::swap(gr, gc);
        at = global.find(gr, gc);
        if (at < 0)
          throw std::invalid_argument(fmt::format(
              "solver_package_loop: {} of stage {} has ({}, {}), which the problem's {} lacks",
              stage.name(), k, gr, gc, name));
      }
      idx[static_cast<std::size_t>(k)].push_back(at);
    }
  return idx;
}

// A Function with the given inputs and the output's sparsity, for the package's metadata.
Function signature(const std::string& name, std::vector<Function::Input> inputs,
                   const codegen::Sparsity& sp) {
  return Function(name, std::move(inputs),
                  {{name, codegen::ExprMatrix(
                              sp, std::vector<Expr>(static_cast<std::size_t>(sp.nnz()), 0.0))}});
}

// The stage functions loop_stage_f, _grad_f, _g, _jac_g, _hess_l of the stage's (k, x, w, q), and
// sigma and lambda for the Hessian; their variables are v = (x, w).
std::vector<Function> stage_functions(const Function& eq) {
  const std::vector<Expr>&x = eq.input(1).symbols, &w = eq.input(2).symbols;
  std::vector<Expr> v = x;
  v.insert(v.end(), w.begin(), w.end());
  const Expr f = eq.output(0).value.nonzeros()[0];
  const std::vector<Expr>& g = eq.output(1).value.nonzeros();
  const Expr sigma = Expr::symbol("sigma");
  const auto lambda = codegen::to_std(codegen::symbols("lambda", eq.nnz_out(1)));
  std::vector<Function::Input> in{
      {"k", eq.input(0).symbols}, {"x", x}, {"w", w}, {"q", eq.input(3).symbols}};
  std::vector<Function> fs{Function("loop_stage_f", in, {{"f", f}}),
                           Function("loop_stage_grad_f", in, {{"grad_f", codegen::gradient(f, v)}}),
                           Function("loop_stage_g", in, {{"g", g}}),
                           Function("loop_stage_jac_g", in, {{"jac_g", codegen::jacobian(g, v)}})};
  in.push_back({"sigma", {sigma}});
  in.push_back({"lambda", lambda});
  fs.emplace_back("loop_stage_hess_l", in,
                  std::vector<Function::Output>{
                      {"hess_l", codegen::lagrangian_hessian(f, g, v, sigma, lambda)}});
  return fs;
}

// Where each element of a stage function's inputs comes from: k, x (p at k = 0, the previous
// stage's w after), w, q, and for the Hessian sigma and lambda, inputs 2 and 3 of hess_l.
std::vector<codegen::StageLoop::Element> stage_gather(const Nlp& nlp, bool hessian) {
  using codegen::StageLoop;
  const Stage& st = *nlp.stage;
  const int sw = nlp.stage_w, sg = nlp.stage_g;
  const StageLoop::Source k{StageLoop::kStageIndex, 0, 0};
  std::vector<StageLoop::Element> gather{{k, k}};
  gather.reserve(static_cast<std::size_t>(1 + st.equations.nnz_in(1) + sw) + st.q_offset.size() +
                 static_cast<std::size_t>(1 + sg));
  for (int i = 0; i < st.equations.nnz_in(1); ++i)
    gather.push_back({{1, st.x0_in_p + i, 0}, {0, st.x_in_w - sw + i, sw}});
  for (int i = 0; i < sw; ++i) gather.push_back({{0, i, sw}, {0, i, sw}});
  for (std::size_t i = 0; i < st.q_offset.size(); ++i) {
    const StageLoop::Source s{1, st.q_offset[i], st.q_stride[i]};
    gather.push_back({s, s});
  }
  if (hessian) {
    gather.push_back({{2, 0, 0}, {2, 0, 0}});
    for (int i = 0; i < sg; ++i) gather.push_back({{3, i, sg}, {3, i, sg}});
  }
  return gather;
}

}  // namespace

codegen::CodeGenerator solver_package_loop(const Nlp& nlp, const std::string& basename,
                                           const codegen::CodeGenOptions& options) {
  nlp.check();
  if (!nlp.stage)
    throw std::invalid_argument("solver_package_loop: problem '" + nlp.name +
                                "' is not made of stages");
  const Stage& st = *nlp.stage;
  const int n = nlp.horizon, sw = nlp.stage_w, sg = nlp.stage_g;
  const int nx = st.equations.nnz_in(1);
  codegen::CodeGenerator cg(basename, options);
  const std::vector<Function> stage = stage_functions(st.equations);
  for (const Function& f : stage) cg.add(f);

  // The global outputs, for their sparsity, and where a stage's nonzeros land in them.
  const Expr sigma = Expr::symbol("sigma");
  const auto lambda = codegen::to_std(codegen::symbols("lambda", nlp.n_g()));
  const codegen::Sparsity sp_jac = codegen::jacobian(nlp.g, nlp.w).sparsity();
  const codegen::Sparsity sp_hess =
      codegen::lagrangian_hessian(nlp.f, nlp.g, nlp.w, sigma, lambda).sparsity();
  auto var = [&](int k, int i) {  // the global variable of the stage variable v[i]
    if (i < nx) return k == 0 ? -1 : sw * (k - 1) + st.x_in_w + i;
    return sw * k + i - nx;
  };
  const std::vector<std::pair<codegen::Sparsity, Place>> outputs{
      {codegen::Sparsity::dense(1),
       [](int, int, int) {
         return std::pair{0, 0};
       }},
      {codegen::Sparsity::dense(nlp.n_w()),
       [&](int k, int r, int) {
         return std::pair{var(k, r), 0};
       }},
      {codegen::Sparsity::dense(nlp.n_g()),
       [&](int k, int r, int) {
         return std::pair{sg * k + r, 0};
       }},
      {sp_jac,
       [&](int k, int r, int c) {
         return std::pair{sg * k + r, var(k, c)};
       }},
      {sp_hess, [&](int k, int r, int c) {
         return std::pair{var(k, r), var(k, c)};
       }}};
  const Function::Input w_in{"w", nlp.w}, p_in{"p", nlp.p};
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string name = kPackageFunctions[i];  // f, grad_f, g, jac_g, hess_l
    const bool hessian = name == "hess_l";
    const auto& [global, place] = outputs[i];
    std::vector<Function::Input> inputs{w_in, p_in};
    if (hessian) {
      inputs.push_back({"sigma", {sigma}});
      inputs.push_back({"lambda", lambda});
    }
    cg.add_loop(signature(name, inputs, global),
                {stage[i].name(), n, stage_gather(nlp, hessian),
                 scatter(stage[i], name, global, place, hessian, n)});
  }
  cg.add(Function("w0", {p_in}, {{"w0", nlp.w0}}));
  add_data(cg, nlp);
  return cg;
}

}  // namespace rmpc::nlp
