#include "rmpc/nlp/solver_package.h"

#include <cctype>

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

  cg.add_define("n_w", nlp.n_w(), "decision variables");
  cg.add_define("n_g", nlp.n_g(), "constraints");
  cg.add_define("n_p", nlp.n_p(), "parameters");
  cg.add_define("horizon", nlp.horizon, "stages; w and g are stored stage by stage");
  cg.add_define("stage_w", nlp.stage_w, "variables per stage");
  cg.add_define("stage_g", nlp.stage_g, "constraints per stage");
  cg.add_array("dims",
               std::vector<int>{nlp.n_w(), nlp.n_g(), nlp.n_p(), nlp.horizon, nlp.stage_w,
                                nlp.stage_g, static_cast<int>(nlp.p_layout.size())},
               "n_w, n_g, n_p, horizon, stage_w, stage_g, parameter blocks");
  cg.add_array("lbw", nlp.lbw, "variable bounds");
  cg.add_array("ubw", nlp.ubw);
  cg.add_array("lbg", nlp.lbg, "constraint bounds");
  cg.add_array("ubg", nlp.ubg);
  std::vector<std::string> names;
  std::vector<int> offsets, sizes;
  for (const Block& b : nlp.p_layout) {
    names.push_back(b.name);
    offsets.push_back(b.offset);
    sizes.push_back(b.size);
  }
  cg.add_strings("p_names", names, "parameter layout: block names, offsets and sizes in p");
  cg.add_array("p_offsets", offsets);
  cg.add_array("p_sizes", sizes);
  return cg;
}

}  // namespace rmpc::nlp
