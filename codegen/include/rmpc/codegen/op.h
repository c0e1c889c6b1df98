// The one table of scalar operations: arity, algebraic properties and C spelling.
// Every pass (construction, interpreter, differentiation, emitter) reads this table, so an
// operation is added in one place.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace rmpc::codegen {

enum class Op : std::uint8_t {
  kConstant,
  kSymbol,
  // binary
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kAtan2,
  kFmin,
  kFmax,
  kLt,
  kLe,
  kEq,
  kNe,
  kAnd,
  kOr,
  kIfElseZero,  // c != 0 ? x : 0; if_else(c, a, b) is built from two of these.
  // unary
  kNeg,
  kSqr,
  kSqrt,
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kExp,
  kLog,
  kTanh,
  kAbs,
  kSign,
  kNot,
  kCount
};

// How the emitter spells an operation in C.
enum class CForm : std::uint8_t {
  kLeaf,       // constants and symbols, printed by the emitter itself
  kInfix,      // a <c> b
  kPrefix,     // <c>a
  kCall,       // <c>(a[, b]), with 'f' appended in single precision
  kSquare,     // a*a
  kCompare,    // (real_t)(a <c> b)
  kLogic,      // (real_t)(a != 0 <c> b != 0)
  kNot,        // (real_t)(a == 0)
  kSign,       // (real_t)((a > 0) - (a < 0))
  kIfElseZero  // (a != 0 ? b : 0)
};

struct OpInfo {
  Op op;
  std::string_view name;  // for messages and debugging
  int arity;
  bool commutative;  // operands are ordered canonically when the node is made
  bool smooth;       // false: derivative is zero almost everywhere (comparisons, sign)
  CForm form;
  std::string_view c;  // operator or function name
};

inline constexpr std::array<OpInfo, static_cast<std::size_t>(Op::kCount)> kOpTable = {{
    {Op::kConstant, "constant", 0, false, false, CForm::kLeaf, ""},
    {Op::kSymbol, "symbol", 0, false, true, CForm::kLeaf, ""},
    {Op::kAdd, "add", 2, true, true, CForm::kInfix, "+"},
    {Op::kSub, "sub", 2, false, true, CForm::kInfix, "-"},
    {Op::kMul, "mul", 2, true, true, CForm::kInfix, "*"},
    {Op::kDiv, "div", 2, false, true, CForm::kInfix, "/"},
    {Op::kPow, "pow", 2, false, true, CForm::kCall, "pow"},
    {Op::kAtan2, "atan2", 2, false, true, CForm::kCall, "atan2"},
    {Op::kFmin, "fmin", 2, true, true, CForm::kCall, "fmin"},
    {Op::kFmax, "fmax", 2, true, true, CForm::kCall, "fmax"},
    {Op::kLt, "lt", 2, false, false, CForm::kCompare, "<"},
    {Op::kLe, "le", 2, false, false, CForm::kCompare, "<="},
    {Op::kEq, "eq", 2, true, false, CForm::kCompare, "=="},
    {Op::kNe, "ne", 2, true, false, CForm::kCompare, "!="},
    {Op::kAnd, "and", 2, true, false, CForm::kLogic, "&&"},
    {Op::kOr, "or", 2, true, false, CForm::kLogic, "||"},
    {Op::kIfElseZero, "if_else_zero", 2, false, true, CForm::kIfElseZero, ""},
    {Op::kNeg, "neg", 1, false, true, CForm::kPrefix, "-"},
    {Op::kSqr, "sqr", 1, false, true, CForm::kSquare, ""},
    {Op::kSqrt, "sqrt", 1, false, true, CForm::kCall, "sqrt"},
    {Op::kSin, "sin", 1, false, true, CForm::kCall, "sin"},
    {Op::kCos, "cos", 1, false, true, CForm::kCall, "cos"},
    {Op::kTan, "tan", 1, false, true, CForm::kCall, "tan"},
    {Op::kAsin, "asin", 1, false, true, CForm::kCall, "asin"},
    {Op::kAcos, "acos", 1, false, true, CForm::kCall, "acos"},
    {Op::kAtan, "atan", 1, false, true, CForm::kCall, "atan"},
    {Op::kExp, "exp", 1, false, true, CForm::kCall, "exp"},
    {Op::kLog, "log", 1, false, true, CForm::kCall, "log"},
    {Op::kTanh, "tanh", 1, false, true, CForm::kCall, "tanh"},
    {Op::kAbs, "abs", 1, false, true, CForm::kCall, "fabs"},
    {Op::kSign, "sign", 1, false, false, CForm::kSign, ""},
    {Op::kNot, "not", 1, false, false, CForm::kNot, ""},
}};

constexpr bool op_table_is_ordered() {
  for (std::size_t i = 0; i < kOpTable.size(); ++i)
    if (static_cast<std::size_t>(kOpTable[i].op) != i) return false;
  return true;
}
static_assert(op_table_is_ordered(), "kOpTable rows must follow the order of enum Op");

constexpr const OpInfo& info(Op op) {
  return kOpTable[static_cast<std::size_t>(op)];
}

// Numerical value of op applied to a (and b for binary operations): the interpreter's and the
// constant folder's definition, which the emitted C reproduces operation for operation.
double evaluate(Op op, double a, double b);

}  // namespace rmpc::codegen
