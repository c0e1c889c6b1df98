#include "rmpc/codegen/function.h"

#include <set>
#include <stdexcept>

#include "rmpc/codegen/substitute.h"

namespace rmpc::codegen {

Function::Function(std::string name, std::vector<Input> inputs, std::vector<Output> outputs)
    : name_(std::move(name)), inputs_(std::move(inputs)), outputs_(std::move(outputs)) {
  const std::string ctx = "Function '" + name_ + "': ";
  std::set<std::string> names;
  for (const auto& in : inputs_)
    if (!names.insert(in.name).second)
      throw std::invalid_argument(ctx + "input name '" + in.name + "' given twice");
  names.clear();
  for (const auto& out : outputs_)
    if (!names.insert(out.name).second)
      throw std::invalid_argument(ctx + "output name '" + out.name + "' given twice");

  std::vector<std::vector<Expr>> in, out;
  std::vector<std::string> out_names;
  for (const auto& i : inputs_) in.push_back(i.symbols);
  for (const auto& o : outputs_) {
    out.push_back(o.value.nonzeros());
    out_names.push_back(o.name);
  }
  try {
    algorithm_ = Algorithm::build(in, out, true, out_names);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(ctx + e.what());
  }
}

int Function::index_in(std::string_view name) const {
  for (int i = 0; i < n_in(); ++i)
    if (name_in(i) == name) return i;
  throw std::out_of_range("Function '" + name_ + "' has no input '" + std::string(name) + "'");
}

int Function::index_out(std::string_view name) const {
  for (int i = 0; i < n_out(); ++i)
    if (name_out(i) == name) return i;
  throw std::out_of_range("Function '" + name_ + "' has no output '" + std::string(name) + "'");
}

std::vector<std::vector<double>> Function::operator()(
    const std::vector<std::vector<double>>& args) const {
  if (static_cast<int>(args.size()) != n_in())
    throw std::invalid_argument("Function '" + name_ + "' takes " + std::to_string(n_in()) +
                                " inputs, got " + std::to_string(args.size()));
  std::vector<const double*> arg;
  for (int i = 0; i < n_in(); ++i) {
    const auto& a = args[static_cast<std::size_t>(i)];
    if (static_cast<int>(a.size()) != nnz_in(i))
      throw std::invalid_argument("Function '" + name_ + "': input '" + name_in(i) + "' has " +
                                  std::to_string(nnz_in(i)) + " elements, got " +
                                  std::to_string(a.size()));
    arg.push_back(a.data());
  }
  std::vector<std::vector<double>> out;
  std::vector<double*> res;
  out.reserve(static_cast<std::size_t>(n_out()));
  res.reserve(static_cast<std::size_t>(n_out()));
  for (int j = 0; j < n_out(); ++j) out.emplace_back(static_cast<std::size_t>(nnz_out(j)));
  for (auto& o : out) res.push_back(o.data());
  std::vector<double> w(static_cast<std::size_t>(work_size()));
  eval(arg.data(), res.data(), w.data());
  return out;
}

void Function::eval(const double* const* arg, double* const* res, double* w) const {
  const double* constants = algorithm_.constants.data();
  auto get = [&](const Operand& o) {
    switch (o.kind) {
      case Operand::Kind::kWork:
        return w[o.index];
      case Operand::Kind::kInput:
        return arg[o.index][o.element];
      case Operand::Kind::kConstant:
        return constants[o.index];
    }
    return 0.0;
  };
  for (const Instruction& ins : algorithm_.instructions) {
    if (ins.kind == Instruction::Kind::kOutput) {
      if (res[ins.dest]) res[ins.dest][ins.element] = get(ins.arg[0]);
      continue;
    }
    const double a = get(ins.arg[0]);
    const double b = info(ins.op).arity == 2 ? get(ins.arg[1]) : 0.0;
    w[ins.dest] = evaluate(ins.op, a, b);
  }
}

std::vector<std::vector<Expr>> Function::call(const std::vector<std::vector<Expr>>& args) const {
  if (static_cast<int>(args.size()) != n_in())
    throw std::invalid_argument("Function '" + name_ + "': called with " +
                                std::to_string(args.size()) + " inputs, takes " +
                                std::to_string(n_in()));
  std::vector<Expr> from, to;
  for (int i = 0; i < n_in(); ++i) {
    const auto& a = args[static_cast<std::size_t>(i)];
    if (static_cast<int>(a.size()) != nnz_in(i))
      throw std::invalid_argument("Function '" + name_ + "': input '" + name_in(i) + "' has " +
                                  std::to_string(nnz_in(i)) + " elements, called with " +
                                  std::to_string(a.size()));
    from.insert(from.end(), input(i).symbols.begin(), input(i).symbols.end());
    to.insert(to.end(), a.begin(), a.end());
  }
  std::vector<Expr> all;
  for (const Output& o : outputs_)
    all.insert(all.end(), o.value.nonzeros().begin(), o.value.nonzeros().end());
  const std::vector<Expr> done = substitute(all, from, to);
  std::vector<std::vector<Expr>> out;
  auto at = done.begin();
  for (const Output& o : outputs_) {
    out.emplace_back(at, at + o.value.nnz());
    at += o.value.nnz();
  }
  return out;
}

}  // namespace rmpc::codegen
