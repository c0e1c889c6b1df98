// Partial derivatives of each operation with respect to its operands, as expressions that may
// reuse the node's own value f (exp, sqrt, tan, tanh, div). The calculus of the op table.
#pragma once

#include <array>

#include "rmpc/codegen/expr.h"

namespace rmpc::codegen {

// For f = op(a, b): {df/da, df/db}; df/db is 0 for unary operations.
std::array<Expr, 2> partials(const Expr& f);

}  // namespace rmpc::codegen
