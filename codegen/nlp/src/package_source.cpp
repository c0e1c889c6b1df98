#include "rmpc/nlp/package_source.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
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

// The horizon loop of one of f, grad_f, g, jac_g, hess_l: calls the stage function for each
// stage and adds the nonzeros of its output into the global output, through the scatter table of
// the stage's kind (interior, first, last, or first and last).
struct LoopOutput {
  std::string name;                 // the global function, e.g. "jac_g"
  const Function* stage = nullptr;  // its stage function
  codegen::Sparsity global;         // the global output's sparsity
  // (global row, global col) of the stage-local nonzero (r, c) of stage k; -1 to drop it.
  std::function<std::pair<int, int>(int k, int r, int c)> place;
  bool hessian = false;  // takes sigma and lambda
};

// Global position of each local nonzero of the stage output at each stage (-1: dropped).
std::vector<std::vector<int>> global_positions(const LoopOutput& o, int n) {
  const auto local = o.stage->sparsity_out(0).triplets();
  std::vector<std::vector<int>> idx(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (const auto& [r, c] : local) {
      auto [gr, gc] = o.place(k, r, c);
      int at = -1;
      if (gr >= 0 && gc >= 0) {
        if (o.hessian && gr < gc) std::swap(gr, gc);
        at = o.global.find(gr, gc);
        if (at < 0)
          throw std::invalid_argument(fmt::format(
              "solver_package_loop: {} of stage {} has ({}, {}), which the problem's {} lacks",
              o.stage->name(), k, gr, gc, o.name));
      }
      idx[static_cast<std::size_t>(k)].push_back(at);
    }
  return idx;
}

// The step between the interior stages' positions (0 below four stages).
long interior_step(const std::vector<std::vector<int>>& idx) {
  if (idx.size() < 4) return 0;
  for (std::size_t e = 0; e < idx[1].size(); ++e)
    if (idx[1][e] >= 0 && idx[2][e] >= 0) return idx[2][e] - idx[1][e];
  return 0;
}

// The scatter table of each kind of stage (1: first, 2: last, 3: both, 0: interior): pairs of
// the local nonzero and its global position less step * k. Throws if a kind's stages differ.
std::map<int, std::vector<long>> scatter_tables(const LoopOutput& o,
                                                const std::vector<std::vector<int>>& idx,
                                                long step) {
  const int n = static_cast<int>(idx.size());
  auto kind = [n](int k) { return (k == 0 ? 1 : 0) + (k == n - 1 ? 2 : 0); };
  std::map<int, std::vector<long>> tables;
  for (int k = 0; k < n; ++k) {
    const std::vector<int>& at = idx[static_cast<std::size_t>(k)];
    std::vector<long> t;
    for (std::size_t e = 0; e < at.size(); ++e)
      if (at[e] >= 0) {
        t.push_back(static_cast<long>(e));
        t.push_back(at[e] - step * k);
      }
    auto [it, added] = tables.emplace(kind(k), t);
    if (!added && it->second != t)
      throw std::invalid_argument(fmt::format(
          "solver_package_loop: the nonzeros of {} do not repeat from stage to stage", o.name));
  }
  return tables;
}

// The C of the loop: the tables, then a function that zeroes the output and, stage by stage,
// gathers the stage's parameters q, calls the stage function and adds its nonzeros.
std::string loop_c(const LoopOutput& o, const Nlp& nlp, const StageTemplate& st,
                   const std::string& pre, const std::map<int, std::vector<long>>& tables,
                   long step, int nq, int loc) {
  const int n = nlp.horizon;
  const std::string real = pre + "real_t";
  std::string c;
  for (const auto& [k, t] : tables)
    if (!t.empty())
      c += fmt::format("static const int {}loop_{}_{}[] = {{{}}};\n", pre, o.name, k,
                       fmt::join(t, ", "));
  c += fmt::format("int {}(const {}** arg, {}** res, {}* w) {{\n", pre + o.name, real, real, real);
  c +=
      fmt::format("  const {0}* v = arg[0];\n  const {0}* p = arg[1];\n  {0}* r = res[0];\n", real);
  c += fmt::format("  {0}* q = w;\n  {0}* loc = w + {1};\n  {0}* sw = w + {2};\n", real, nq,
                   nq + loc);
  c += fmt::format("  const {}* sarg[5];\n  {}* sres[1];\n", real, real);
  c += "  const int* t = 0;\n  int k, e, n = 0;\n  if (!r) return 0;\n";
  c += fmt::format("  for (e = 0; e < {}; ++e) r[e] = 0;\n", o.global.nnz());
  c += fmt::format("  sarg[2] = q;\n  sarg[3] = {};\n  sres[0] = loc;\n",
                   o.hessian ? "arg[2]" : "0");
  c += fmt::format("  for (k = 0; k < {}; ++k) {{\n", n);
  c += fmt::format("    switch ((k == 0) + 2 * (k == {})) {{\n", n - 1);
  for (const auto& [k, t] : tables) {
    if (t.empty())
      c += fmt::format("      case {}: t = 0; n = 0; break;\n", k);
    else
      c += fmt::format("      case {0}: t = {1}loop_{2}_{0}; n = {3}; break;\n", k, pre, o.name,
                       t.size() / 2);
  }
  c += "      default: return 1;\n    }\n";
  for (int i = 0; i < nq; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (st.q_stride[ui] == 0)
      c += fmt::format("    q[{}] = p[{}];\n", i, st.q_offset[ui]);
    else
      c += fmt::format("    q[{}] = p[{} + {} * k];\n", i, st.q_offset[ui], st.q_stride[ui]);
  }
  c += fmt::format("    sarg[0] = k == 0 ? p + {} : v + {} * (k - 1) + {};\n", st.x0_in_p,
                   nlp.stage_w, st.x_in_w);
  c += fmt::format("    sarg[1] = v + {} * k;\n", nlp.stage_w);
  c += o.hessian ? fmt::format("    sarg[4] = arg[3] ? arg[3] + {} * k : 0;\n", nlp.stage_g)
                 : std::string("    sarg[4] = 0;\n");
  c += fmt::format("    if ({}{}(sarg, sres, sw)) return 1;\n", pre, o.stage->name());
  c +=
      fmt::format("    for (e = 0; e < n; ++e) r[{} * k + t[2 * e + 1]] += loc[t[2 * e]];\n", step);
  c += "  }\n  return 0;\n}\n";
  return c;
}

std::string loop_definition(const LoopOutput& o, const Nlp& nlp, const StageTemplate& st,
                            const codegen::CodeGenOptions& options, int* work_size) {
  const std::vector<std::vector<int>> idx = global_positions(o, nlp.horizon);
  const long step = interior_step(idx);
  const std::map<int, std::vector<long>> tables = scatter_tables(o, idx, step);
  const int nq = static_cast<int>(st.q.size());
  const int loc = o.stage->nnz_out(0);
  *work_size = nq + loc + std::max(o.stage->work_size(), 1);
  return loop_c(o, nlp, st, options.prefix, tables, step, nq, loc);
}

// A Function with the inputs of f and the output's sparsity, for the package's metadata.
Function signature(const std::string& name, std::vector<Function::Input> inputs,
                   const std::string& out, const codegen::Sparsity& sp) {
  return Function(
      name, std::move(inputs),
      {{out, codegen::ExprMatrix(sp, std::vector<Expr>(static_cast<std::size_t>(sp.nnz()), 0.0))}});
}

}  // namespace

// NOLINTNEXTLINE(readability-function-size): one short step per function of the package, in order
codegen::CodeGenerator solver_package_loop(const Nlp& nlp, const StageTemplate& st,
                                           const std::string& basename,
                                           const codegen::CodeGenOptions& options) {
  nlp.check();
  const int n = nlp.horizon, sw = nlp.stage_w, sg = nlp.stage_g;
  const int nx = static_cast<int>(st.x.size()), nq = static_cast<int>(st.q.size());
  auto fail = [](const std::string& why) {
    throw std::invalid_argument("solver_package_loop: " + why);
  };
  if (n < 1 || static_cast<int>(st.w.size()) != sw || static_cast<int>(st.g.size()) != sg ||
      n * sw != nlp.n_w() || n * sg != nlp.n_g())
    fail("the stage does not match the problem's stage structure");
  if (st.x_in_w < 0 || st.x_in_w + nx > sw || st.x0_in_p < 0 || st.x0_in_p + nx > nlp.n_p())
    fail("the stage's state is not inside w and p");
  if (static_cast<int>(st.q_offset.size()) != nq || static_cast<int>(st.q_stride.size()) != nq)
    fail("q_offset and q_stride must have one entry per stage parameter");
  for (int i = 0; i < nq; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (st.q_offset[ui] < 0 || st.q_stride[ui] < 0 ||
        st.q_offset[ui] + st.q_stride[ui] * (n - 1) >= nlp.n_p())
      fail("a stage parameter is outside p");
  }

  // The global outputs, for their sparsity.
  const Expr sigma = Expr::symbol("sigma");
  const auto lambda = codegen::to_std(codegen::symbols("lambda", nlp.n_g()));
  const Function::Input w{"w", nlp.w}, p{"p", nlp.p};
  const codegen::Sparsity sp_jac = codegen::jacobian(nlp.g, nlp.w).sparsity();
  const codegen::Sparsity sp_hess =
      codegen::lagrangian_hessian(nlp.f, nlp.g, nlp.w, sigma, lambda).sparsity();

  // The stage functions, all of (x, w, q, sigma, lambda) of one stage.
  std::vector<Expr> v = st.x;
  v.insert(v.end(), st.w.begin(), st.w.end());
  const Expr s_sigma = Expr::symbol("sigma");
  const auto s_lambda = codegen::to_std(codegen::symbols("lambda", sg));
  const std::vector<Function::Input> in{
      {"x", st.x}, {"w", st.w}, {"q", st.q}, {"sigma", {s_sigma}}, {"lambda", s_lambda}};
  const Function stage_f("loop_stage_f", in, {{"f", st.f}});
  const Function stage_grad("loop_stage_grad_f", in, {{"grad_f", codegen::gradient(st.f, v)}});
  const Function stage_g("loop_stage_g", in, {{"g", st.g}});
  const Function stage_jac("loop_stage_jac_g", in, {{"jac_g", codegen::jacobian(st.g, v)}});
  const Function stage_hess(
      "loop_stage_hess_l", in,
      {{"hess_l", codegen::lagrangian_hessian(st.f, st.g, v, s_sigma, s_lambda)}});

  codegen::CodeGenerator cg(basename, options);
  for (const Function* f : {&stage_f, &stage_grad, &stage_g, &stage_jac, &stage_hess}) cg.add(*f);

  auto var = [&](int k, int i) {  // global variable of the stage-local variable i
    if (i < nx) return k == 0 ? -1 : sw * (k - 1) + st.x_in_w + i;
    return sw * k + i - nx;
  };
  const std::vector<LoopOutput> outputs{{"f", &stage_f, codegen::Sparsity::dense(1),
                                         [](int, int, int) {
                                           return std::pair{0, 0};
                                         }},
                                        {"grad_f", &stage_grad, codegen::Sparsity::dense(nlp.n_w()),
                                         [&](int k, int r, int) {
                                           return std::pair{var(k, r), 0};
                                         }},
                                        {"g", &stage_g, codegen::Sparsity::dense(nlp.n_g()),
                                         [&](int k, int r, int) {
                                           return std::pair{sg * k + r, 0};
                                         }},
                                        {"jac_g", &stage_jac, sp_jac,
                                         [&](int k, int r, int c) {
                                           return std::pair{sg * k + r, var(k, c)};
                                         }},
                                        {"hess_l", &stage_hess, sp_hess,
                                         [&](int k, int r, int c) {
                                           return std::pair{var(k, r), var(k, c)};
                                         },
                                         true}};
  for (const LoopOutput& o : outputs) {
    int work = 0;
    std::string definition = loop_definition(o, nlp, st, options, &work);
    std::vector<Function::Input> inputs{w, p};
    if (o.hessian) {
      inputs.push_back({"sigma", {sigma}});
      inputs.push_back({"lambda", lambda});
    }
    cg.add_custom(signature(o.name, inputs, o.name, o.global), work, std::move(definition));
  }
  cg.add(Function("w0", {p}, {{"w0", nlp.w0}}));
  add_data(cg, nlp);
  return cg;
}

}  // namespace rmpc::nlp
