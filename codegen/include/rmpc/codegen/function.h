// Function: named symbolic inputs and outputs compiled into an Algorithm. It is evaluated
// numerically by the interpreter (the reference the generated C is tested against) and handed
// to the CodeGenerator to become C.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rmpc/codegen/algorithm.h"
#include "rmpc/codegen/expr.h"
#include "rmpc/codegen/expr_matrix.h"
#include "rmpc/codegen/sparsity.h"

namespace rmpc::codegen {

class Function {
 public:
  struct Input {
    std::string name;
    std::vector<Expr> symbols;  // a dense column of distinct symbols
  };
  struct Output {
    std::string name;
    ExprMatrix value;
  };

  // Throws std::invalid_argument for an input element that is not a symbol, a symbol given
  // twice, a name given twice, and an output that depends on a symbol that is not an input.
  Function(std::string name, std::vector<Input> inputs, std::vector<Output> outputs);

  const std::string& name() const { return name_; }
  int n_in() const { return static_cast<int>(inputs_.size()); }
  int n_out() const { return static_cast<int>(outputs_.size()); }
  const Input& input(int i) const { return inputs_.at(static_cast<std::size_t>(i)); }
  const Output& output(int i) const { return outputs_.at(static_cast<std::size_t>(i)); }
  const std::string& name_in(int i) const { return input(i).name; }
  const std::string& name_out(int i) const { return output(i).name; }
  Sparsity sparsity_in(int i) const { return Sparsity::dense(nnz_in(i)); }
  const Sparsity& sparsity_out(int i) const { return output(i).value.sparsity(); }
  int nnz_in(int i) const { return static_cast<int>(input(i).symbols.size()); }
  int nnz_out(int i) const { return sparsity_out(i).nnz(); }
  int index_in(std::string_view name) const;  // throws std::out_of_range naming it
  int index_out(std::string_view name) const;

  const Algorithm& algorithm() const { return algorithm_; }
  int work_size() const { return algorithm_.work_size; }
  int n_operations() const { return algorithm_.n_operations; }

  // Interpreter, checked: one vector per input with nnz_in(i) values; returns the nonzeros of
  // each output. Throws std::invalid_argument on a wrong number of inputs or a wrong size.
  std::vector<std::vector<double>> operator()(const std::vector<std::vector<double>>& args) const;
  // Interpreter, unchecked and allocation-free, with the calling convention of the emitted C:
  // arg[i] points to nnz_in(i) values, res[j] to nnz_out(j) (or is null to skip the output),
  // w to work_size() values.
  void eval(const double* const* arg, double* const* res, double* w) const;
  // Symbolic call: the nonzeros of each output with input i's symbols replaced by args[i]
  // (nnz_in(i) expressions), as if the outputs had been built on args directly. Throws
  // std::invalid_argument on a wrong number of inputs or a wrong size, naming the function.
  std::vector<std::vector<Expr>> call(const std::vector<std::vector<Expr>>& args) const;

 private:
  std::string name_;
  std::vector<Input> inputs_;
  std::vector<Output> outputs_;
  Algorithm algorithm_;
};

}  // namespace rmpc::codegen
