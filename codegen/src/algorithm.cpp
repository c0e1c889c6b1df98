#include "rmpc/codegen/algorithm.h"

#include <array>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "node.h"
#include "topological_order.h"

namespace rmpc::codegen {
namespace {

[[noreturn]] void throw_free_symbol(const Node* n, const std::vector<std::vector<Expr>>& outputs,
                                    const std::vector<std::string>& output_names) {
  // Name the first output that needs it (the error path only: one traversal per output).
  std::string out = "?";
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    if (TopologicalOrder::of(outputs[j]).position.count(n)) {
      out = j < output_names.size() ? "'" + output_names[j] + "'" : std::to_string(j);
      break;
    }
  }
  throw std::invalid_argument("free symbol '" + n->name() + "' in output " + out +
                              " is not an input");
}

// For each sin (cos) node, the position of the later cos (sin) node of the same operand, or -1;
// the later one has -1.
std::vector<int> sin_cos_partners(const TopologicalOrder& order,
                                  const std::vector<std::array<int, 2>>& dep_pos) {
  const std::size_t n = order.nodes.size();
  std::vector<int> partner(n, -1);
  std::unordered_map<int, int> sin_of, cos_of;  // operand position -> first sin (cos) on it
  for (std::size_t p = 0; p < n; ++p) {
    const Op op = order.nodes[p].op();
    if (op != Op::kSin && op != Op::kCos) continue;
    auto& mine = op == Op::kSin ? sin_of : cos_of;
    auto& other = op == Op::kSin ? cos_of : sin_of;
    const int x = dep_pos[p][0];
    const auto o = other.find(x);
    if (o != other.end() && o->second >= 0) {
      partner[static_cast<std::size_t>(o->second)] = static_cast<int>(p);
      o->second = -1;  // paired
      mine.emplace(x, -1);
    } else {
      mine.emplace(x, static_cast<int>(p));
    }
  }
  return partner;
}

}  // namespace

// Everything below works on positions in the topological order, so each operand costs one hash
// lookup (its position), done once; the passes themselves index plain vectors.
Algorithm Algorithm::build(const std::vector<std::vector<Expr>>& inputs,
                           const std::vector<std::vector<Expr>>& outputs, bool reuse_slots,
                           const std::vector<std::string>& output_names) {
  std::unordered_map<const Node*, Operand> input_of;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    for (std::size_t k = 0; k < inputs[i].size(); ++k) {
      const Expr& s = inputs[i][k];
      if (!s.is_symbol())
        throw std::invalid_argument("input " + std::to_string(i) + " element " + std::to_string(k) +
                                    " is '" + to_string(s) + "', not a symbol");
      const Operand op{Operand::Kind::kInput, static_cast<std::int32_t>(i),
                       static_cast<std::int32_t>(k)};
      if (!input_of.emplace(s.node(), op).second)
        throw std::invalid_argument("symbol '" + s.name() + "' appears twice among the inputs");
    }
  }

  std::vector<Expr> roots;
  for (const auto& out : outputs) roots.insert(roots.end(), out.begin(), out.end());
  const TopologicalOrder order = TopologicalOrder::of(roots);
  const std::size_t n = order.nodes.size();

  // Per node: a leaf operand (input or constant), or the positions of its operands.
  Algorithm alg;
  std::vector<char> is_leaf(n, 0);
  std::vector<Operand> leaf(n);
  std::vector<std::array<int, 2>> dep_pos(n, {-1, -1});
  for (std::size_t p = 0; p < n; ++p) {
    const Node* node = order.nodes[p].node();
    if (node->op() == Op::kConstant) {
      is_leaf[p] = 1;
      leaf[p] = {Operand::Kind::kConstant, static_cast<std::int32_t>(alg.constants.size()), 0};
      alg.constants.push_back(node->value());
    } else if (node->op() == Op::kSymbol) {
      auto it = input_of.find(node);
      if (it == input_of.end()) throw_free_symbol(node, outputs, output_names);
      is_leaf[p] = 1;
      leaf[p] = it->second;
    } else {
      for (int a = 0; a < info(node->op()).arity; ++a)
        dep_pos[p][static_cast<std::size_t>(a)] = order.position.at(node->dep(a));
    }
  }

  // Where each node's outputs are written, in output order, as compressed lists per node:
  // right after the node is computed, so that its slot can be released early. Leaf outputs are
  // written first.
  std::vector<int> write_begin(n + 1, 0);
  std::vector<std::pair<int, int>> write_list;
  {
    std::vector<int> pos_of_write;
    for (const auto& out : outputs)
      for (const Expr& e : out) {
        const int p = order.at(e);
        pos_of_write.push_back(p);
        ++write_begin[static_cast<std::size_t>(p) + 1];
      }
    for (std::size_t p = 0; p < n; ++p) write_begin[p + 1] += write_begin[p];
    std::vector<int> fill(write_begin.begin(), write_begin.end() - 1);
    write_list.resize(pos_of_write.size());
    std::size_t w = 0;
    for (std::size_t j = 0; j < outputs.size(); ++j)
      for (std::size_t k = 0; k < outputs[j].size(); ++k)
        write_list[static_cast<std::size_t>(fill[static_cast<std::size_t>(pos_of_write[w++])]++)] =
            {static_cast<int>(j), static_cast<int>(k)};
  }

  // Pass 1: the instructions, with value_of naming the node each one computes or outputs.
  std::vector<int> value_of;
  std::vector<int> computed_at(n, -1);  // node position -> its instruction
  auto add_writes = [&](std::size_t p) {
    for (int q = write_begin[p]; q < write_begin[p + 1]; ++q) {
      Instruction ins;
      ins.kind = Instruction::Kind::kOutput;
      ins.dest = write_list[static_cast<std::size_t>(q)].first;
      ins.element = write_list[static_cast<std::size_t>(q)].second;
      if (is_leaf[p]) ins.arg[0] = leaf[p];
      alg.instructions.push_back(ins);
      value_of.push_back(static_cast<int>(p));
    }
  };
  alg.instructions.reserve(n + write_list.size());
  value_of.reserve(n + write_list.size());
  for (std::size_t p = 0; p < n; ++p)
    if (is_leaf[p]) add_writes(p);
  auto add_compute = [&](std::size_t p) {
    Instruction ins;
    ins.op = order.nodes[p].op();
    computed_at[p] = static_cast<int>(alg.instructions.size());
    alg.instructions.push_back(ins);
    value_of.push_back(static_cast<int>(p));
    ++alg.n_operations;
  };
  const std::vector<int> partner = sin_cos_partners(order, dep_pos);
  for (std::size_t p = 0; p < n; ++p) {
    if (is_leaf[p] || computed_at[p] >= 0) continue;
    add_compute(p);
    // The cosine of the same angle right after the sine (or the reverse), before either's
    // outputs: with no branch between them a C compiler computes both with one sincos call.
    // The later one moves up, which keeps the order topological: its operand comes before both.
    const int q = partner[p];
    if (q >= 0) add_compute(static_cast<std::size_t>(q));
    add_writes(p);
    if (q >= 0) add_writes(static_cast<std::size_t>(q));
  }

  // Liveness: the last instruction reading each computed node.
  const std::size_t n_ins = alg.instructions.size();
  std::vector<int> last_use(n, -1);
  for (std::size_t q = 0; q < n_ins; ++q) {
    const auto p = static_cast<std::size_t>(value_of[q]);
    if (alg.instructions[q].kind == Instruction::Kind::kOutput) {
      if (!is_leaf[p]) last_use[p] = static_cast<int>(q);
      continue;
    }
    for (int d : dep_pos[p])
      if (d >= 0 && !is_leaf[static_cast<std::size_t>(d)])
        last_use[static_cast<std::size_t>(d)] = static_cast<int>(q);
  }
  // Nodes whose slot is released at each instruction, as compressed lists.
  std::vector<int> release_begin(n_ins + 1, 0), release_list;
  for (std::size_t p = 0; p < n; ++p)
    if (last_use[p] >= 0) ++release_begin[static_cast<std::size_t>(last_use[p]) + 1];
  for (std::size_t q = 0; q < n_ins; ++q) release_begin[q + 1] += release_begin[q];
  {
    std::vector<int> fill(release_begin.begin(), release_begin.end() - 1);
    release_list.resize(static_cast<std::size_t>(release_begin[n_ins]));
    // By increasing instruction of the released node, so slots are freed in a fixed order.
    for (std::size_t q = 0; q < n_ins; ++q) {
      if (alg.instructions[q].kind != Instruction::Kind::kCompute) continue;
      const auto p = static_cast<std::size_t>(value_of[q]);
      if (last_use[p] >= 0)
        release_list[static_cast<std::size_t>(fill[static_cast<std::size_t>(last_use[p])]++)] =
            static_cast<int>(p);
    }
  }

  // Pass 2: operands and destination slots.
  std::vector<int> slot_of(n, -1);
  std::priority_queue<int, std::vector<int>, std::greater<>> free_slots;
  auto operand = [&](int d) {
    const auto p = static_cast<std::size_t>(d);
    if (is_leaf[p]) return leaf[p];
    return Operand{Operand::Kind::kWork, slot_of[p], 0};
  };
  for (std::size_t q = 0; q < n_ins; ++q) {
    Instruction& ins = alg.instructions[q];
    const int p = value_of[q];
    if (ins.kind == Instruction::Kind::kOutput) {
      ins.arg[0] = operand(p);
    } else {
      const auto& deps = dep_pos[static_cast<std::size_t>(p)];
      for (std::size_t a = 0; a < 2; ++a)
        if (deps[a] >= 0) ins.arg[a] = operand(deps[a]);
    }
    if (reuse_slots)
      for (int r = release_begin[q]; r < release_begin[q + 1]; ++r)
        free_slots.push(
            slot_of[static_cast<std::size_t>(release_list[static_cast<std::size_t>(r)])]);
    if (ins.kind == Instruction::Kind::kCompute) {
      int s;
      if (reuse_slots && !free_slots.empty()) {
        s = free_slots.top();
        free_slots.pop();
      } else {
        s = alg.work_size++;
      }
      slot_of[static_cast<std::size_t>(p)] = s;
      ins.dest = s;
    }
  }
  return alg;
}

}  // namespace rmpc::codegen
