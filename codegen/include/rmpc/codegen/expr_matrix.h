// ExprMatrix: a sparse matrix of expressions, its sparsity and its structural nonzeros in the
// sparsity's storage order. What Jacobians and Hessians return and what a Function outputs.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rmpc/codegen/expr.h"
#include "rmpc/codegen/sparsity.h"

namespace rmpc::codegen {

class ExprMatrix {
 public:
  ExprMatrix() = default;
  ExprMatrix(Sparsity sparsity, std::vector<Expr> nonzeros)
      : sparsity_(std::move(sparsity)), nonzeros_(std::move(nonzeros)) {
    if (static_cast<int>(nonzeros_.size()) != sparsity_.nnz())
      throw std::invalid_argument("ExprMatrix: " + std::to_string(nonzeros_.size()) +
                                  " nonzeros for a sparsity with " +
                                  std::to_string(sparsity_.nnz()));
  }
  // A dense column vector.
  ExprMatrix(std::vector<Expr> column)  // NOLINT(google-explicit-constructor)
      : sparsity_(Sparsity::dense(static_cast<int>(column.size()))), nonzeros_(std::move(column)) {}
  ExprMatrix(Expr scalar)  // NOLINT(google-explicit-constructor)
      : ExprMatrix(Sparsity::dense(1), std::vector<Expr>{std::move(scalar)}) {}

  const Sparsity& sparsity() const { return sparsity_; }
  const std::vector<Expr>& nonzeros() const { return nonzeros_; }
  int rows() const { return sparsity_.rows(); }
  int cols() const { return sparsity_.cols(); }
  int nnz() const { return sparsity_.nnz(); }
  // Entry (r, c): the structural nonzero or the constant 0.
  Expr operator()(int r, int c) const {
    const int k = sparsity_.find(r, c);
    return k < 0 ? Expr(0.0) : nonzeros_[static_cast<std::size_t>(k)];
  }

 private:
  Sparsity sparsity_;
  std::vector<Expr> nonzeros_;
};

}  // namespace rmpc::codegen
