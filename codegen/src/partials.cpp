#include "partials.h"

#include <stdexcept>
#include <string>

namespace rmpc::codegen {

std::array<Expr, 2> partials(const Expr& f) {
  const Op op = f.op();
  if (info(op).arity == 0) return {Expr(0.0), Expr(0.0)};
  const Expr a = f.dep(0);
  const Expr b = info(op).arity == 2 ? f.dep(1) : Expr(0.0);
  switch (op) {
    case Op::kAdd:
      return {1.0, 1.0};
    case Op::kSub:
      return {1.0, -1.0};
    case Op::kMul:
      return {b, a};
    case Op::kDiv: {
      const Expr inv = 1.0 / b;
      return {inv, -(f * inv)};
    }
    case Op::kPow:
      // d/db is only needed where the exponent is not constant; a constant b has no adjoint.
      return {b * pow(a, b - 1.0), b.is_constant() ? Expr(0.0) : log(a) * f};
    case Op::kAtan2: {  // f = atan2(a, b)
      const Expr r2 = sqr(a) + sqr(b);
      return {b / r2, -(a / r2)};
    }
    case Op::kFmin:
      return {a <= b, b < a};
    case Op::kFmax:
      return {a >= b, b > a};
    case Op::kIfElseZero:
      return {0.0, if_else_zero(a, 1.0)};
    case Op::kNeg:
      return {-1.0, 0.0};
    case Op::kSqr:
      return {2.0 * a, 0.0};
    case Op::kSqrt:
      return {0.5 / f, 0.0};
    case Op::kSin:
      return {cos(a), 0.0};
    case Op::kCos:
      return {-sin(a), 0.0};
    case Op::kTan:
      return {1.0 + sqr(f), 0.0};
    case Op::kAsin:
      return {1.0 / sqrt(1.0 - sqr(a)), 0.0};
    case Op::kAcos:
      return {-1.0 / sqrt(1.0 - sqr(a)), 0.0};
    case Op::kAtan:
      return {1.0 / (1.0 + sqr(a)), 0.0};
    case Op::kExp:
      return {f, 0.0};
    case Op::kLog:
      return {1.0 / a, 0.0};
    case Op::kTanh:
      return {1.0 - sqr(f), 0.0};
    case Op::kAbs:
      return {sign(a), 0.0};
    case Op::kLt:
    case Op::kLe:
    case Op::kEq:
    case Op::kNe:
    case Op::kAnd:
    case Op::kOr:
    case Op::kSign:
    case Op::kNot:
      return {0.0, 0.0};
    case Op::kConstant:
    case Op::kSymbol:
    case Op::kCount:
      break;
  }
  throw std::logic_error("partials: no derivative for '" + std::string(info(op).name) + "'");
}

}  // namespace rmpc::codegen
