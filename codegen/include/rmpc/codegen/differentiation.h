// Automatic differentiation on the expression graph. Every result is a new expression in the
// same graph, so derivatives can be differentiated again, evaluated, or emitted as C.
// Variables must be distinct symbols; anything else throws std::invalid_argument naming it.
#pragma once

#include <vector>

#include "rmpc/codegen/expr.h"
#include "rmpc/codegen/expr_matrix.h"

namespace rmpc::codegen {

// Forward mode: the directional derivative J(x) dx of f, one sweep.
std::vector<Expr> forward(const std::vector<Expr>& f, const std::vector<Expr>& x,
                          const std::vector<Expr>& dx);

// Reverse mode: the adjoint J(x)^T adj_f of f, one sweep. Its cost is a small multiple of the
// cost of f (the cheap gradient principle), whatever the number of variables.
std::vector<Expr> reverse(const std::vector<Expr>& f, const std::vector<Expr>& x,
                          const std::vector<Expr>& adj_f);

std::vector<Expr> gradient(const Expr& f, const std::vector<Expr>& x);

// The sparse Jacobian df/dx: only structural nonzeros are built, one reverse sweep per row over
// that row's own subgraph, so the work follows the nonzeros, not rows x columns.
ExprMatrix jacobian(const std::vector<Expr>& f, const std::vector<Expr>& x);

// The lower triangle (row >= column) of the Hessian of the Lagrangian
// sigma f + lambda' g with respect to x, with its sparsity.
ExprMatrix lagrangian_hessian(const Expr& f, const std::vector<Expr>& g, const std::vector<Expr>& x,
                              const Expr& sigma, const std::vector<Expr>& lambda);

}  // namespace rmpc::codegen
