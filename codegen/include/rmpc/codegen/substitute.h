// substitute: an expression graph with some of its symbols replaced by other expressions, rebuilt
// through Expr::make, so that constants put in for symbols fold and the result is the graph that
// building the same expressions on the replacements directly would give.
#pragma once

#include <vector>

#include "rmpc/codegen/expr.h"

namespace rmpc::codegen {

// ex with every from[i] (a symbol) replaced by to[i]. Throws std::invalid_argument when from and
// to differ in size or from holds an expression that is not a symbol.
std::vector<Expr> substitute(const std::vector<Expr>& ex, const std::vector<Expr>& from,
                             const std::vector<Expr>& to);

}  // namespace rmpc::codegen
