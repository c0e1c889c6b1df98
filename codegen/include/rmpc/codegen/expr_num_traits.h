// Eigen::NumTraits<Expr>: symbolic vectors and matrices through Eigen, so model code is written
// with Eigen::Matrix<T, 3, 1> and runs unchanged with T = double and T = Expr.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rmpc/codegen/expr.h"

namespace Eigen {

template <>
struct NumTraits<rmpc::codegen::Expr> : GenericNumTraits<rmpc::codegen::Expr> {
  using Real = rmpc::codegen::Expr;
  using NonInteger = rmpc::codegen::Expr;
  using Literal = rmpc::codegen::Expr;
  using Nested = rmpc::codegen::Expr;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};

}  // namespace Eigen

namespace rmpc::codegen {

template <int Rows = Eigen::Dynamic>
using ExprVector = Eigen::Matrix<Expr, Rows, 1>;
using ExprMatrixXd = Eigen::Matrix<Expr, Eigen::Dynamic, Eigen::Dynamic>;

// A vector of n fresh symbols named name_0 .. name_{n-1}.
inline ExprVector<> symbols(const std::string& name, int n) {
  ExprVector<> v(n);
  for (int i = 0; i < n; ++i) v[i] = Expr::symbol(name + "_" + std::to_string(i));
  return v;
}

template <class Derived>
std::vector<Expr> to_std(const Eigen::MatrixBase<Derived>& m) {
  std::vector<Expr> out;
  out.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index j = 0; j < m.cols(); ++j)  // column-major, as the emitted C stores matrices
    for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(m(i, j));
  return out;
}

}  // namespace rmpc::codegen
