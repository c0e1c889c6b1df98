#include "rmpc/codegen/expr.h"

#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

#include "node.h"

namespace rmpc::codegen {

Expr::Expr() : Expr(0.0) {}
Expr::Expr(double value) : node_(Node::ptr(Node::constant(value))) {}

Expr Expr::symbol(std::string name) {
  return Node::symbol(std::move(name));
}

Op Expr::op() const {
  return node_->op();
}
std::uint64_t Expr::id() const {
  return node_->id();
}
std::uint64_t Expr::hash() const {
  return node_->hash();
}

bool Expr::is_constant(double v) const {
  return is_constant() && node_->value() == v;
}

double Expr::value() const {
  if (!is_constant())
    throw std::logic_error("Expr::value: '" + to_string(*this) + "' is not a constant");
  return node_->value();
}

const std::string& Expr::name() const {
  if (!is_symbol())
    throw std::logic_error("Expr::name: '" + to_string(*this) + "' is not a symbol");
  return node_->name();
}

Expr Expr::dep(int i) const {
  if (i < 0 || i >= arity())
    throw std::out_of_range("Expr::dep: operand " + std::to_string(i) + " of a '" +
                            std::string(info(op()).name) + "' node");
  return Node::wrap(node_->dep_ptr(i));
}

std::size_t Expr::n_nodes() const {
  std::unordered_set<const Node*> seen;
  std::vector<const Node*> stack{node_.get()};
  while (!stack.empty()) {
    const Node* n = stack.back();
    stack.pop_back();
    if (!seen.insert(n).second) continue;
    for (int i = 0; i < info(n->op()).arity; ++i) stack.push_back(n->dep(i));
  }
  return seen.size();
}

Expr Expr::make(Op op, const Expr& a, const Expr& b) {
  const OpInfo& oi = info(op);
  if (oi.arity == 0)
    throw std::logic_error("Expr::make: '" + std::string(oi.name) + "' takes no operands");
  if (a.is_constant() && (oi.arity == 1 || b.is_constant()))
    return Expr(evaluate(op, a.value(), oi.arity == 2 ? b.value() : 0.0));
  // The identities below hold exactly in IEEE arithmetic for finite operands; x*0 -> 0 and
  // x-x -> 0 are the two that assume finiteness, as in every symbolic framework.
  // Negations are moved outwards where IEEE gives bit-identical results (a + -b is a - b,
  // -a * b is -(a * b)), so that reverse mode does not pile up sign flips.
  const bool neg_a = a.op() == Op::kNeg, neg_b = oi.arity == 2 && b.op() == Op::kNeg;
  switch (op) {
    case Op::kAdd:
      if (a.is_zero()) return b;
      if (b.is_zero()) return a;
      if (neg_b) return make(Op::kSub, a, b.dep(0));
      if (neg_a) return make(Op::kSub, b, a.dep(0));
      break;
    case Op::kSub:
      if (b.is_zero()) return a;
      if (a.is_zero()) return make(Op::kNeg, b);
      if (a.is(b)) return Expr(0.0);
      if (neg_b) return make(Op::kAdd, a, b.dep(0));
      break;
    case Op::kMul:
      if (a.is_zero() || b.is_zero()) return Expr(0.0);
      if (a.is_one()) return b;
      if (b.is_one()) return a;
      if (a.is_constant(-1.0)) return make(Op::kNeg, b);
      if (b.is_constant(-1.0)) return make(Op::kNeg, a);
      if (neg_a || neg_b)
        return neg_a && neg_b
                   ? make(Op::kMul, a.dep(0), b.dep(0))
                   : make(Op::kNeg, make(Op::kMul, neg_a ? a.dep(0) : a, neg_b ? b.dep(0) : b));
      break;
    case Op::kDiv:
      if (b.is_one()) return a;
      if (b.is_constant(-1.0)) return make(Op::kNeg, a);
      if (neg_a || neg_b)
        return neg_a && neg_b
                   ? make(Op::kDiv, a.dep(0), b.dep(0))
                   : make(Op::kNeg, make(Op::kDiv, neg_a ? a.dep(0) : a, neg_b ? b.dep(0) : b));
      break;
    case Op::kPow:
      if (b.is_zero()) return Expr(1.0);
      if (b.is_one()) return a;
      if (b.is_constant(2.0)) return make(Op::kSqr, a);
      break;
    case Op::kNeg:
      if (a.op() == Op::kNeg) return a.dep(0);
      break;
    case Op::kIfElseZero:
      if (a.is_constant()) return a.value() != 0 ? b : Expr(0.0);
      if (b.is_zero()) return Expr(0.0);
      break;
    default:
      break;
  }
  if (oi.commutative && canonical_less(b.node(), a.node())) return Node::intern(op, b, a);
  return Node::intern(op, a, b);
}

Expr& Expr::operator+=(const Expr& b) {
  return *this = *this + b;
}
Expr& Expr::operator-=(const Expr& b) {
  return *this = *this - b;
}
Expr& Expr::operator*=(const Expr& b) {
  return *this = *this * b;
}
Expr& Expr::operator/=(const Expr& b) {
  return *this = *this / b;
}

Expr operator+(const Expr& a, const Expr& b) {
  return Expr::make(Op::kAdd, a, b);
}
Expr operator-(const Expr& a, const Expr& b) {
  return Expr::make(Op::kSub, a, b);
}
Expr operator*(const Expr& a, const Expr& b) {
  return Expr::make(Op::kMul, a, b);
}
Expr operator/(const Expr& a, const Expr& b) {
  return Expr::make(Op::kDiv, a, b);
}
Expr operator-(const Expr& a) {
  return Expr::make(Op::kNeg, a);
}

Expr operator<(const Expr& a, const Expr& b) {
  return Expr::make(Op::kLt, a, b);
}
Expr operator<=(const Expr& a, const Expr& b) {
  return Expr::make(Op::kLe, a, b);
}
Expr operator>(const Expr& a, const Expr& b) {
  return Expr::make(Op::kLt, b, a);
}
Expr operator>=(const Expr& a, const Expr& b) {
  return Expr::make(Op::kLe, b, a);
}
Expr operator==(const Expr& a, const Expr& b) {
  return Expr::make(Op::kEq, a, b);
}
Expr operator!=(const Expr& a, const Expr& b) {
  return Expr::make(Op::kNe, a, b);
}
Expr operator&&(const Expr& a, const Expr& b) {
  return Expr::make(Op::kAnd, a, b);
}
Expr operator||(const Expr& a, const Expr& b) {
  return Expr::make(Op::kOr, a, b);
}
Expr operator!(const Expr& a) {
  return Expr::make(Op::kNot, a);
}

Expr sqr(const Expr& x) {
  return Expr::make(Op::kSqr, x);
}
Expr sqrt(const Expr& x) {
  return Expr::make(Op::kSqrt, x);
}
Expr sin(const Expr& x) {
  return Expr::make(Op::kSin, x);
}
Expr cos(const Expr& x) {
  return Expr::make(Op::kCos, x);
}
Expr tan(const Expr& x) {
  return Expr::make(Op::kTan, x);
}
Expr asin(const Expr& x) {
  return Expr::make(Op::kAsin, x);
}
Expr acos(const Expr& x) {
  return Expr::make(Op::kAcos, x);
}
Expr atan(const Expr& x) {
  return Expr::make(Op::kAtan, x);
}
Expr exp(const Expr& x) {
  return Expr::make(Op::kExp, x);
}
Expr log(const Expr& x) {
  return Expr::make(Op::kLog, x);
}
Expr tanh(const Expr& x) {
  return Expr::make(Op::kTanh, x);
}
Expr abs(const Expr& x) {
  return Expr::make(Op::kAbs, x);
}
Expr fabs(const Expr& x) {
  return Expr::make(Op::kAbs, x);
}
Expr sign(const Expr& x) {
  return Expr::make(Op::kSign, x);
}
Expr atan2(const Expr& y, const Expr& x) {
  return Expr::make(Op::kAtan2, y, x);
}
Expr fmin(const Expr& a, const Expr& b) {
  return Expr::make(Op::kFmin, a, b);
}
Expr fmax(const Expr& a, const Expr& b) {
  return Expr::make(Op::kFmax, a, b);
}
Expr pow(const Expr& x, const Expr& y) {
  return Expr::make(Op::kPow, x, y);
}
Expr pow(const Expr& x, int n) {
  return Expr::make(Op::kPow, x, Expr(n));
}
Expr pow(const Expr& x, double y) {
  return Expr::make(Op::kPow, x, Expr(y));
}

Expr if_else_zero(const Expr& c, const Expr& x) {
  return Expr::make(Op::kIfElseZero, c, x);
}
Expr if_else(const Expr& c, const Expr& a, const Expr& b) {
  if (a.is(b)) return a;
  return if_else_zero(c, a) + if_else_zero(!c, b);
}

namespace {
void print(std::ostream& os, const Expr& e) {
  const OpInfo& oi = info(e.op());
  switch (e.op()) {
    case Op::kConstant: {
      std::ostringstream s;
      s.precision(17);
      s << e.value();
      os << s.str();
      return;
    }
    case Op::kSymbol:
      os << e.name();
      return;
    default:
      break;
  }
  if (oi.form == CForm::kInfix) {
    os << '(';
    print(os, e.dep(0));
    os << oi.c;
    print(os, e.dep(1));
    os << ')';
    return;
  }
  os << oi.name << '(';
  print(os, e.dep(0));
  if (oi.arity == 2) {
    os << ", ";
    print(os, e.dep(1));
  }
  os << ')';
}
}  // namespace

std::ostream& operator<<(std::ostream& os, const Expr& e) {
  print(os, e);
  return os;
}

std::string to_string(const Expr& e) {
  std::ostringstream s;
  s << e;
  return s.str();
}

}  // namespace rmpc::codegen
