// Post-order of the nodes reachable from a set of roots: every node after its operands, each
// node once, roots visited in order. Iterative, so deep graphs cannot overflow the stack.
#pragma once

#include <unordered_map>
#include <vector>

#include "node.h"

namespace rmpc::codegen {

struct TopologicalOrder {
  std::vector<Expr> nodes;                        // sorted
  std::unordered_map<const Node*, int> position;  // node -> index in nodes

  int at(const Expr& e) const { return position.at(e.node()); }
  static TopologicalOrder of(const std::vector<Expr>& roots);
};

}  // namespace rmpc::codegen
