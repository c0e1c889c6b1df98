#include "rmpc/codegen/substitute.h"

#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace rmpc::codegen {

std::vector<Expr> substitute(const std::vector<Expr>& ex, const std::vector<Expr>& from,
                             const std::vector<Expr>& to) {
  if (from.size() != to.size())
    throw std::invalid_argument("substitute: " + std::to_string(from.size()) + " symbols but " +
                                std::to_string(to.size()) + " replacements");
  std::unordered_map<const Node*, Expr> done;
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (!from[i].is_symbol())
      throw std::invalid_argument("substitute: element " + std::to_string(i) +
                                  " of the replaced expressions is not a symbol");
    done.emplace(from[i].node(), to[i]);
  }
  // Depth-first without recursion: the graphs of long horizons are deep.
  std::vector<std::pair<Expr, bool>> stack;
  for (const Expr& root : ex) {
    stack.emplace_back(root, false);
    while (!stack.empty()) {
      auto [e, expanded] = stack.back();
      stack.pop_back();
      if (done.count(e.node())) continue;
      if (e.arity() == 0) {  // a constant, or a symbol that stays
        done.emplace(e.node(), e);
        continue;
      }
      if (!expanded) {
        stack.emplace_back(e, true);
        for (int i = 0; i < e.arity(); ++i)
          if (!done.count(e.dep(i).node())) stack.emplace_back(e.dep(i), false);
        continue;
      }
      const Expr a = done.at(e.dep(0).node());
      done.emplace(e.node(), e.arity() == 2 ? Expr::make(e.op(), a, done.at(e.dep(1).node()))
                                            : Expr::make(e.op(), a));
    }
  }
  std::vector<Expr> out;
  out.reserve(ex.size());
  for (const Expr& e : ex) out.push_back(done.at(e.node()));
  return out;
}

}  // namespace rmpc::codegen
