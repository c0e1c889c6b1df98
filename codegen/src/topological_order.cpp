#include "topological_order.h"

namespace rmpc::codegen {

TopologicalOrder TopologicalOrder::of(const std::vector<Expr>& roots) {
  TopologicalOrder t;
  struct Frame {
    const Node::Ptr* n;
    int next;  // next operand to visit
  };
  std::vector<Frame> stack;
  for (const Expr& root : roots) {
    if (!t.position.emplace(root.node(), -1).second) continue;
    stack.push_back({&Node::ptr(root), 0});
    while (!stack.empty()) {
      Frame& f = stack.back();
      const Node& n = **f.n;
      if (f.next < info(n.op()).arity) {
        const Node::Ptr& d = n.dep_ptr(f.next++);
        if (t.position.emplace(d.get(), -1).second) stack.push_back({&d, 0});
        continue;
      }
      t.position[&n] = static_cast<int>(t.nodes.size());
      t.nodes.push_back(Node::wrap(*f.n));
      stack.pop_back();
    }
  }
  return t;
}

}  // namespace rmpc::codegen
