#include "rmpc/codegen/algorithm.h"

#include <bit>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "node.h"
#include "topological_order.h"

namespace rmpc::codegen {

Algorithm Algorithm::build(const std::vector<std::vector<Expr>>& inputs,
                           const std::vector<std::vector<Expr>>& outputs, bool reuse_slots,
                           const std::vector<std::string>& output_names) {
  std::unordered_map<const Node*, Operand> leaf;  // input symbols, then constants
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    for (std::size_t k = 0; k < inputs[i].size(); ++k) {
      const Expr& s = inputs[i][k];
      if (!s.is_symbol())
        throw std::invalid_argument("input " + std::to_string(i) + " element " + std::to_string(k) +
                                    " is '" + to_string(s) + "', not a symbol");
      const Operand op{Operand::Kind::kInput, static_cast<std::int32_t>(i),
                       static_cast<std::int32_t>(k)};
      if (!leaf.emplace(s.node(), op).second)
        throw std::invalid_argument("symbol '" + s.name() + "' appears twice among the inputs");
    }
  }

  std::vector<Expr> roots;
  for (const auto& out : outputs) roots.insert(roots.end(), out.begin(), out.end());
  const TopologicalOrder order = TopologicalOrder::of(roots);
  std::vector<const Node*> nodes;
  for (const Expr& e : order.nodes) nodes.push_back(e.node());

  Algorithm alg;
  for (const Node* n : nodes) {
    if (n->op() == Op::kConstant) {
      leaf.emplace(
          n, Operand{Operand::Kind::kConstant, static_cast<std::int32_t>(alg.constants.size()), 0});
      alg.constants.push_back(n->value());
    } else if (n->op() == Op::kSymbol && !leaf.count(n)) {
      // Name the first output that needs it.
      for (std::size_t j = 0; j < outputs.size(); ++j) {
        if (TopologicalOrder::of(outputs[j]).position.count(n)) {
          const std::string out =
              j < output_names.size() ? "'" + output_names[j] + "'" : std::to_string(j);
          throw std::invalid_argument("free symbol '" + n->name() + "' in output " + out +
                                      " is not an input");
        }
      }
    }
  }

  // Where each node's outputs are written: right after the node is computed, so its slot can
  // be released early. Leaf outputs are written first.
  std::unordered_map<const Node*, std::vector<std::pair<int, int>>> writes;
  for (std::size_t j = 0; j < outputs.size(); ++j)
    for (std::size_t k = 0; k < outputs[j].size(); ++k)
      writes[outputs[j][k].node()].emplace_back(static_cast<int>(j), static_cast<int>(k));

  // Pass 1: instructions over node positions; pass 2 turns positions into slots.
  std::vector<const Node*> value_of;  // instruction -> node it computes or outputs
  auto add_writes = [&](const Node* n, Operand src) {
    auto it = writes.find(n);
    if (it == writes.end()) return;
    for (auto [j, k] : it->second) {
      Instruction ins;
      ins.kind = Instruction::Kind::kOutput;
      ins.dest = j;
      ins.element = k;
      ins.arg[0] = src;
      alg.instructions.push_back(ins);
      value_of.push_back(n);
    }
  };
  for (const Node* n : nodes)
    if (auto it = leaf.find(n); it != leaf.end()) add_writes(n, it->second);

  std::unordered_map<const Node*, int> computed_at;  // node -> its instruction
  for (const Node* n : nodes) {
    if (leaf.count(n)) continue;
    Instruction ins;
    ins.op = n->op();
    computed_at.emplace(n, static_cast<int>(alg.instructions.size()));
    alg.instructions.push_back(ins);
    value_of.push_back(n);
    ++alg.n_operations;
    add_writes(n, Operand{});
  }

  // Liveness: last instruction reading each computed value.
  std::vector<int> last_use(alg.instructions.size(), -1);
  for (std::size_t p = 0; p < alg.instructions.size(); ++p) {
    const Instruction& ins = alg.instructions[p];
    const Node* n = value_of[p];
    if (ins.kind == Instruction::Kind::kOutput) {
      if (auto it = computed_at.find(n); it != computed_at.end())
        last_use[static_cast<std::size_t>(it->second)] = static_cast<int>(p);
      continue;
    }
    for (int a = 0; a < info(n->op()).arity; ++a)
      if (auto it = computed_at.find(n->dep(a)); it != computed_at.end())
        last_use[static_cast<std::size_t>(it->second)] = static_cast<int>(p);
  }

  std::vector<int> slot_of(alg.instructions.size(), -1);
  std::priority_queue<int, std::vector<int>, std::greater<>> free_slots;
  std::vector<std::vector<int>> release_at(alg.instructions.size());
  for (std::size_t p = 0; p < last_use.size(); ++p)
    if (last_use[p] >= 0)
      release_at[static_cast<std::size_t>(last_use[p])].push_back(static_cast<int>(p));
  auto operand = [&](const Node* d) {
    if (auto it = leaf.find(d); it != leaf.end()) return it->second;
    return Operand{Operand::Kind::kWork, slot_of[static_cast<std::size_t>(computed_at.at(d))], 0};
  };
  for (std::size_t p = 0; p < alg.instructions.size(); ++p) {
    Instruction& ins = alg.instructions[p];
    const Node* n = value_of[p];
    if (ins.kind == Instruction::Kind::kOutput) {
      if (computed_at.count(n)) ins.arg[0] = operand(n);
    } else {
      for (int a = 0; a < info(n->op()).arity; ++a) ins.arg[a] = operand(n->dep(a));
    }
    if (reuse_slots)
      for (int q : release_at[p]) free_slots.push(slot_of[static_cast<std::size_t>(q)]);
    if (ins.kind == Instruction::Kind::kCompute) {
      int s;
      if (reuse_slots && !free_slots.empty()) {
        s = free_slots.top();
        free_slots.pop();
      } else {
        s = alg.work_size++;
      }
      slot_of[p] = s;
      ins.dest = s;
    }
  }
  return alg;
}

}  // namespace rmpc::codegen
