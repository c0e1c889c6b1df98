// Expr: the symbolic scalar. An immutable, cheap-to-copy handle to a hash-consed node of the
// expression graph: building the same operation on the same operands twice gives the same node,
// constants are folded and the safe identities (x+0, x*1, x*0, x-x, -(-x), x/1) are applied as
// nodes are made. Arithmetic reads like double arithmetic, so model code templated on the scalar
// runs unchanged with double and with Expr.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include "rmpc/codegen/op.h"

namespace rmpc::codegen {

class Node;

class Expr {
 public:
  Expr();              // the constant 0, as Eigen and value-initialisation expect
  Expr(double value);  // NOLINT(google-explicit-constructor): constants mix freely with symbols
  Expr(int value) : Expr(static_cast<double>(value)) {}  // NOLINT(google-explicit-constructor)

  // A new symbol, distinct from every other symbol even of the same name.
  static Expr symbol(std::string name);

  Op op() const;
  bool is_constant() const { return op() == Op::kConstant; }
  bool is_symbol() const { return op() == Op::kSymbol; }
  bool is_constant(double v) const;  // constant with exactly this value (0 and -0 both match 0)
  bool is_zero() const { return is_constant(0.0); }
  bool is_one() const { return is_constant(1.0); }
  double value() const;             // throws std::logic_error unless is_constant()
  const std::string& name() const;  // throws std::logic_error unless is_symbol()
  int arity() const { return info(op()).arity; }
  Expr dep(int i) const;  // operand i of an operation

  // Identity of the node: equal for structurally identical expressions (hash-consing).
  bool is(const Expr& other) const { return node_ == other.node_; }
  const Node* node() const { return node_.get(); }
  std::uint64_t id() const;    // creation serial number, unique per node
  std::uint64_t hash() const;  // structural hash, independent of creation order

  // Number of distinct nodes reachable from this expression (leaves included).
  std::size_t n_nodes() const;

  Expr& operator+=(const Expr& b);
  Expr& operator-=(const Expr& b);
  Expr& operator*=(const Expr& b);
  Expr& operator/=(const Expr& b);

  // Makes op(a, b) with folding and simplification; the entry point of every operation.
  static Expr make(Op op, const Expr& a, const Expr& b = Expr());

 private:
  explicit Expr(std::shared_ptr<const Node> node) : node_(std::move(node)) {}
  friend class Node;
  std::shared_ptr<const Node> node_;
};

// Arithmetic.
Expr operator+(const Expr& a, const Expr& b);
Expr operator-(const Expr& a, const Expr& b);
Expr operator*(const Expr& a, const Expr& b);
Expr operator/(const Expr& a, const Expr& b);
Expr operator-(const Expr& a);
inline Expr operator+(const Expr& a) {
  return a;
}

// Comparisons and logic are symbolic: they give 1 or 0 when evaluated.
Expr operator<(const Expr& a, const Expr& b);
Expr operator<=(const Expr& a, const Expr& b);
Expr operator>(const Expr& a, const Expr& b);
Expr operator>=(const Expr& a, const Expr& b);
Expr operator==(const Expr& a, const Expr& b);
Expr operator!=(const Expr& a, const Expr& b);
Expr operator&&(const Expr& a, const Expr& b);
Expr operator||(const Expr& a, const Expr& b);
Expr operator!(const Expr& a);

// Elementary functions, found by argument-dependent lookup next to std:: for double.
Expr sqr(const Expr& x);
Expr sqrt(const Expr& x);
Expr sin(const Expr& x);
Expr cos(const Expr& x);
Expr tan(const Expr& x);
Expr asin(const Expr& x);
Expr acos(const Expr& x);
Expr atan(const Expr& x);
Expr exp(const Expr& x);
Expr log(const Expr& x);
Expr tanh(const Expr& x);
Expr abs(const Expr& x);
Expr fabs(const Expr& x);
Expr sign(const Expr& x);
Expr atan2(const Expr& y, const Expr& x);
Expr fmin(const Expr& a, const Expr& b);
Expr fmax(const Expr& a, const Expr& b);
Expr pow(const Expr& x, const Expr& y);
Expr pow(const Expr& x, int n);  // pow(x, 0) = 1, pow(x, 1) = x, pow(x, 2) = sqr(x)
Expr pow(const Expr& x, double y);

// Branch-free selection: both branches are evaluated, the condition picks one.
Expr if_else_zero(const Expr& c, const Expr& x);
Expr if_else(const Expr& c, const Expr& a, const Expr& b);

std::ostream& operator<<(std::ostream& os, const Expr& e);
std::string to_string(const Expr& e);

// sqr for double, so templated model code can write sqr(x) for both scalars.
inline double sqr(double x) {
  return x * x;
}

}  // namespace rmpc::codegen
