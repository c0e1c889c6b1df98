#include "rmpc/codegen/differentiation.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "node.h"
#include "partials.h"
#include "topological_order.h"

namespace rmpc::codegen {
namespace {

// Variables -> their position; throws unless they are distinct symbols.
std::unordered_map<const Node*, int> variables(const std::vector<Expr>& x, const char* who) {
  std::unordered_map<const Node*, int> col;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!x[i].is_symbol())
      throw std::invalid_argument(std::string(who) + ": cannot differentiate with respect to x[" +
                                  std::to_string(i) + "] = '" + to_string(x[i]) +
                                  "', which is not a symbol");
    if (!col.emplace(x[i].node(), static_cast<int>(i)).second)
      throw std::invalid_argument(std::string(who) + ": symbol '" + x[i].name() +
                                  "' appears twice among the variables");
  }
  return col;
}

void check_size(std::size_t got, std::size_t want, const char* who, const char* what) {
  if (got != want)
    throw std::invalid_argument(std::string(who) + ": " + what + " has " + std::to_string(got) +
                                " elements, expected " + std::to_string(want));
}

// One reverse sweep's bookkeeping over a topological order: adjoints accumulate into operands
// as node by node is visited from the last to the first.
class AdjointSweep {
 public:
  AdjointSweep(const TopologicalOrder& order, const std::unordered_map<const Node*, int>& col)
      : order_(order),
        adj_(order.nodes.size()),
        has_(order.nodes.size(), 0),
        depends_(order.nodes.size(), 0),
        col_of_(order.nodes.size(), -1),
        partials_(order.nodes.size()) {
    // Only nodes that depend on a variable carry adjoints: no work is spent on constant
    // subexpressions such as parameters.
    for (std::size_t i = 0; i < order.nodes.size(); ++i) {
      const Expr& e = order.nodes[i];
      if (auto it = col.find(e.node()); it != col.end()) {
        col_of_[i] = it->second;
        depends_[i] = 1;
      }
      for (int k = 0; k < e.arity(); ++k)
        if (depends_[static_cast<std::size_t>(order.at(e.dep(k)))]) depends_[i] = 1;
    }
  }

  bool depends(int i) const { return depends_[static_cast<std::size_t>(i)] != 0; }
  int column(int i) const { return col_of_[static_cast<std::size_t>(i)]; }

  void seed(int i, const Expr& a) { add(i, a, false); }
  bool has(int i) const { return has_[static_cast<std::size_t>(i)] != 0; }
  const Expr& adjoint(int i) const { return adj_[static_cast<std::size_t>(i)]; }
  void clear(int i) {
    has_[static_cast<std::size_t>(i)] = 0;
    adj_[static_cast<std::size_t>(i)] = Expr();
  }

  // Pushes node i's adjoint into its operands. The contributions are formed to keep the cheap
  // gradient bound: a partial of +-1 adds or subtracts the adjoint itself, a negated partial is
  // subtracted rather than negated, and a quotient shares adj/b between both operands.
  void propagate(int i) {
    if (!has(i)) return;
    const Expr& e = order_.nodes[static_cast<std::size_t>(i)];
    const int arity = e.arity();
    if (arity == 0) return;
    const Expr& a = adjoint(i);
    if (e.op() == Op::kDiv) {
      const int j0 = order_.at(e.dep(0)), j1 = order_.at(e.dep(1));
      const Expr da = a / e.dep(1);
      if (depends(j0)) add(j0, da, false);
      if (depends(j1)) add(j1, da * e, true);
      return;
    }
    auto& p = partials_[static_cast<std::size_t>(i)];
    if (!p) p = partials(e);
    for (int k = 0; k < arity; ++k) {
      const Expr& d = (*p)[static_cast<std::size_t>(k)];
      const int j = order_.at(e.dep(k));
      if (d.is_zero() || !depends(j)) continue;
      if (d.is_one())
        add(j, a, false);
      else if (d.is_constant(-1.0))
        add(j, a, true);
      else if (d.op() == Op::kNeg)
        add(j, d.dep(0) * a, true);
      else
        add(j, d * a, false);
    }
  }

 private:
  void add(int j, const Expr& c, bool negate) {
    auto& slot = adj_[static_cast<std::size_t>(j)];
    auto& h = has_[static_cast<std::size_t>(j)];
    if (!h)
      slot = negate ? -c : c;
    else
      slot = negate ? slot - c : slot + c;
    h = 1;
  }

  const TopologicalOrder& order_;
  std::vector<Expr> adj_;
  std::vector<char> has_;
  std::vector<char> depends_;
  std::vector<int> col_of_;
  std::vector<std::optional<std::array<Expr, 2>>> partials_;  // cached across sweeps
};

struct Entry {
  int row, col;
  Expr value;
};

ExprMatrix assemble(int rows, int cols, std::vector<Entry> entries) {
  std::sort(entries.begin(), entries.end(), [](const Entry& p, const Entry& q) {
    return p.col != q.col ? p.col < q.col : p.row < q.row;
  });
  std::vector<std::pair<int, int>> rc;
  std::vector<Expr> nz;
  rc.reserve(entries.size());
  nz.reserve(entries.size());
  for (auto& e : entries) {
    rc.emplace_back(e.row, e.col);
    nz.push_back(std::move(e.value));
  }
  return ExprMatrix(Sparsity::from_triplets(rows, cols, rc), std::move(nz));
}

// Row-by-row reverse sweeps over each row's own subgraph; lower keeps columns <= row only.
ExprMatrix sparse_jacobian(const std::vector<Expr>& f, const std::vector<Expr>& x, bool lower,
                           const char* who) {
  const auto col = variables(x, who);
  const TopologicalOrder order = TopologicalOrder::of(f);
  const std::size_t n = order.nodes.size();
  AdjointSweep sweep(order, col);
  std::vector<int> stamp(n, -1), local, stack, next;
  std::vector<Entry> entries;
  for (std::size_t r = 0; r < f.size(); ++r) {
    const int root = order.at(f[r]);
    if (!sweep.depends(root)) continue;
    // Post-order of the row's dependent subgraph.
    local.clear();
    stack.assign(1, root);
    stamp[static_cast<std::size_t>(root)] = static_cast<int>(r);
    next.assign(1, 0);
    while (!stack.empty()) {
      const int i = stack.back();
      const Expr& e = order.nodes[static_cast<std::size_t>(i)];
      int& k = next.back();
      if (k < e.arity()) {
        const int j = order.at(e.dep(k++));
        if (sweep.depends(j) && stamp[static_cast<std::size_t>(j)] != static_cast<int>(r)) {
          stamp[static_cast<std::size_t>(j)] = static_cast<int>(r);
          stack.push_back(j);
          next.push_back(0);
        }
        continue;
      }
      local.push_back(i);
      stack.pop_back();
      next.pop_back();
    }
    sweep.seed(root, 1.0);
    for (auto it = local.rbegin(); it != local.rend(); ++it) {
      const int i = *it;
      const int c = sweep.column(i);
      // Contributions that cancel exactly (d/dx of (x + y) - x) leave the constant 0: not a
      // structural nonzero.
      if (c >= 0 && sweep.has(i) && !sweep.adjoint(i).is_zero() &&
          (!lower || c <= static_cast<int>(r)))
        entries.push_back({static_cast<int>(r), c, sweep.adjoint(i)});
      sweep.propagate(i);
    }
    for (int i : local) sweep.clear(i);
  }
  return assemble(static_cast<int>(f.size()), static_cast<int>(x.size()), std::move(entries));
}

}  // namespace

std::vector<Expr> forward(const std::vector<Expr>& f, const std::vector<Expr>& x,
                          const std::vector<Expr>& dx) {
  const auto col = variables(x, "forward");
  check_size(dx.size(), x.size(), "forward", "the direction dx");
  const TopologicalOrder order = TopologicalOrder::of(f);
  std::vector<Expr> t(order.nodes.size());
  std::vector<char> has(order.nodes.size(), 0);
  for (std::size_t i = 0; i < order.nodes.size(); ++i) {
    const Expr& e = order.nodes[i];
    if (auto it = col.find(e.node()); it != col.end()) {
      t[i] = dx[static_cast<std::size_t>(it->second)];
      has[i] = 1;
      continue;
    }
    if (e.arity() == 0) continue;
    std::array<Expr, 2> p;
    bool have_p = false;
    for (int k = 0; k < e.arity(); ++k) {
      const auto j = static_cast<std::size_t>(order.at(e.dep(k)));
      if (!has[j]) continue;
      if (!have_p) {
        p = partials(e);
        have_p = true;
      }
      const Expr term = p[static_cast<std::size_t>(k)] * t[j];
      t[i] = has[i] ? t[i] + term : term;
      has[i] = 1;
    }
  }
  std::vector<Expr> out;
  out.reserve(f.size());
  for (const Expr& e : f) {
    const auto i = static_cast<std::size_t>(order.at(e));
    out.push_back(has[i] ? t[i] : Expr(0.0));
  }
  return out;
}

std::vector<Expr> reverse(const std::vector<Expr>& f, const std::vector<Expr>& x,
                          const std::vector<Expr>& adj_f) {
  const auto col = variables(x, "reverse");
  check_size(adj_f.size(), f.size(), "reverse", "the adjoint adj_f");
  const TopologicalOrder order = TopologicalOrder::of(f);
  AdjointSweep sweep(order, col);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const int r = order.at(f[i]);
    if (!adj_f[i].is_zero() && sweep.depends(r)) sweep.seed(r, adj_f[i]);
  }
  for (int i = static_cast<int>(order.nodes.size()) - 1; i >= 0; --i) sweep.propagate(i);
  std::vector<Expr> out;
  out.reserve(x.size());
  for (const Expr& xi : x) {
    auto it = order.position.find(xi.node());
    out.push_back(it != order.position.end() && sweep.has(it->second) ? sweep.adjoint(it->second)
                                                                      : Expr(0.0));
  }
  return out;
}

std::vector<Expr> gradient(const Expr& f, const std::vector<Expr>& x) {
  return reverse({f}, x, {Expr(1.0)});
}

ExprMatrix jacobian(const std::vector<Expr>& f, const std::vector<Expr>& x) {
  return sparse_jacobian(f, x, false, "jacobian");
}

ExprMatrix lagrangian_hessian(const Expr& f, const std::vector<Expr>& g, const std::vector<Expr>& x,
                              const Expr& sigma, const std::vector<Expr>& lambda) {
  check_size(lambda.size(), g.size(), "lagrangian_hessian", "lambda");
  std::vector<Expr> roots{f}, seeds{sigma};
  roots.insert(roots.end(), g.begin(), g.end());
  seeds.insert(seeds.end(), lambda.begin(), lambda.end());
  const std::vector<Expr> grad = reverse(roots, x, seeds);
  return sparse_jacobian(grad, x, true, "lagrangian_hessian");
}

}  // namespace rmpc::codegen
