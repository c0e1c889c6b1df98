#include "rmpc/codegen/op.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rmpc::codegen {

double evaluate(Op op, double a, double b) {
  switch (op) {
    case Op::kAdd:
      return a + b;
    case Op::kSub:
      return a - b;
    case Op::kMul:
      return a * b;
    case Op::kDiv:
      return a / b;
    case Op::kPow:
      return std::pow(a, b);
    case Op::kAtan2:
      return std::atan2(a, b);
    case Op::kFmin:
      return std::fmin(a, b);
    case Op::kFmax:
      return std::fmax(a, b);
    case Op::kLt:
      return a < b ? 1.0 : 0.0;
    case Op::kLe:
      return a <= b ? 1.0 : 0.0;
    case Op::kEq:
      return a == b ? 1.0 : 0.0;
    case Op::kNe:
      return a != b ? 1.0 : 0.0;
    case Op::kAnd:
      return (a != 0 && b != 0) ? 1.0 : 0.0;
    case Op::kOr:
      return (a != 0 || b != 0) ? 1.0 : 0.0;
    case Op::kIfElseZero:
      return a != 0 ? b : 0.0;
    case Op::kNeg:
      return -a;
    case Op::kSqr:
      return a * a;
    case Op::kSqrt:
      return std::sqrt(a);
    case Op::kSin:
      return std::sin(a);
    case Op::kCos:
      return std::cos(a);
    case Op::kTan:
      return std::tan(a);
    case Op::kAsin:
      return std::asin(a);
    case Op::kAcos:
      return std::acos(a);
    case Op::kAtan:
      return std::atan(a);
    case Op::kExp:
      return std::exp(a);
    case Op::kLog:
      return std::log(a);
    case Op::kTanh:
      return std::tanh(a);
    case Op::kAbs:
      return std::fabs(a);
    case Op::kSign:
      return static_cast<double>((a > 0) - (a < 0));
    case Op::kNot:
      return a == 0 ? 1.0 : 0.0;
    case Op::kConstant:
    case Op::kSymbol:
    case Op::kCount:
      break;
  }
  throw std::logic_error("evaluate: '" + std::string(info(op).name) + "' is not an operation");
}

}  // namespace rmpc::codegen
