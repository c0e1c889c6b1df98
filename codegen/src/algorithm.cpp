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

// The inputs' symbols, each with the operand that reads it.
std::unordered_map<const Node*, Operand> input_operands(
    const std::vector<std::vector<Expr>>& inputs) {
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
  return input_of;
}

// The passes of Algorithm::build and what they share. Everything works on positions in the
// topological order, so each operand costs one hash lookup (its position), done once; the
// passes themselves index plain vectors.
class Builder {
 public:
  explicit Builder(const TopologicalOrder& order)
      : order_(order),
        n_(order.nodes.size()),
        is_leaf_(n_, 0),
        leaf_(n_),
        dep_pos_(n_, {-1, -1}),
        write_begin_(n_ + 1, 0),
        computed_at_(n_, -1) {}

  // Per node: a leaf operand (input or constant), or the positions of its operands.
  void classify(const std::unordered_map<const Node*, Operand>& input_of,
                const std::vector<std::vector<Expr>>& outputs,
                const std::vector<std::string>& output_names);
  // Where each node's outputs are written, in output order, as compressed lists per node:
  // right after the node is computed, so that its slot can be released early.
  void plan_writes(const std::vector<std::vector<Expr>>& outputs);
  // Pass 1: the instructions, with value_of_ naming the node each one computes or outputs.
  // Leaf outputs are written first.
  void emit_instructions();
  // Liveness: the nodes whose slot is released at each instruction, as compressed lists.
  void plan_releases();
  // Pass 2: operands and destination slots.
  void assign_slots(bool reuse_slots);

  Algorithm take() { return std::move(alg_); }

 private:
  void add_writes(std::size_t p);
  void add_compute(std::size_t p);
  Operand operand(int d) const {
    const auto p = static_cast<std::size_t>(d);
    if (is_leaf_[p]) return leaf_[p];
    return Operand{Operand::Kind::kWork, slot_of_[p], 0};
  }

  const TopologicalOrder& order_;
  const std::size_t n_;
  Algorithm alg_;
  std::vector<char> is_leaf_;
  std::vector<Operand> leaf_;
  std::vector<std::array<int, 2>> dep_pos_;
  std::vector<int> write_begin_;
  std::vector<std::pair<int, int>> write_list_;
  std::vector<int> value_of_;
  std::vector<int> computed_at_;  // node position -> its instruction
  std::vector<int> release_begin_, release_list_;
  std::vector<int> slot_of_;
};

void Builder::classify(const std::unordered_map<const Node*, Operand>& input_of,
                       const std::vector<std::vector<Expr>>& outputs,
                       const std::vector<std::string>& output_names) {
  for (std::size_t p = 0; p < n_; ++p) {
    const Node* node = order_.nodes[p].node();
    if (node->op() == Op::kConstant) {
      is_leaf_[p] = 1;
      leaf_[p] = {Operand::Kind::kConstant, static_cast<std::int32_t>(alg_.constants.size()), 0};
      alg_.constants.push_back(node->value());
    } else if (node->op() == Op::kSymbol) {
      auto it = input_of.find(node);
      if (it == input_of.end()) throw_free_symbol(node, outputs, output_names);
      is_leaf_[p] = 1;
      leaf_[p] = it->second;
    } else {
      for (int a = 0; a < info(node->op()).arity; ++a)
        dep_pos_[p][static_cast<std::size_t>(a)] = order_.position.at(node->dep(a));
    }
  }
}

void Builder::plan_writes(const std::vector<std::vector<Expr>>& outputs) {
  std::vector<int> pos_of_write;
  for (const auto& out : outputs)
    for (const Expr& e : out) {
      const int p = order_.at(e);
      pos_of_write.push_back(p);
      ++write_begin_[static_cast<std::size_t>(p) + 1];
    }
  for (std::size_t p = 0; p < n_; ++p) write_begin_[p + 1] += write_begin_[p];
  std::vector<int> fill(write_begin_.begin(), write_begin_.end() - 1);
  write_list_.resize(pos_of_write.size());
  std::size_t w = 0;
  for (std::size_t j = 0; j < outputs.size(); ++j)
    for (std::size_t k = 0; k < outputs[j].size(); ++k)
      write_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pos_of_write[w++])]++)] = {
          static_cast<int>(j), static_cast<int>(k)};
}

void Builder::add_writes(std::size_t p) {
  for (int q = write_begin_[p]; q < write_begin_[p + 1]; ++q) {
    Instruction ins;
    ins.kind = Instruction::Kind::kOutput;
    ins.dest = write_list_[static_cast<std::size_t>(q)].first;
    ins.element = write_list_[static_cast<std::size_t>(q)].second;
    if (is_leaf_[p]) ins.arg[0] = leaf_[p];
    alg_.instructions.push_back(ins);
    value_of_.push_back(static_cast<int>(p));
  }
}

void Builder::add_compute(std::size_t p) {
  Instruction ins;
  ins.op = order_.nodes[p].op();
  computed_at_[p] = static_cast<int>(alg_.instructions.size());
  alg_.instructions.push_back(ins);
  value_of_.push_back(static_cast<int>(p));
  ++alg_.n_operations;
}

void Builder::emit_instructions() {
  alg_.instructions.reserve(n_ + write_list_.size());
  value_of_.reserve(n_ + write_list_.size());
  for (std::size_t p = 0; p < n_; ++p)
    if (is_leaf_[p]) add_writes(p);
  const std::vector<int> partner = sin_cos_partners(order_, dep_pos_);
  for (std::size_t p = 0; p < n_; ++p) {
    if (is_leaf_[p] || computed_at_[p] >= 0) continue;
    add_compute(p);
    // The cosine of the same angle right after the sine (or the reverse), before either's
    // outputs: with no branch between them a C compiler computes both with one sincos call.
    // The later one moves up, which keeps the order topological: its operand comes before both.
    const int q = partner[p];
    if (q >= 0) add_compute(static_cast<std::size_t>(q));
    add_writes(p);
    if (q >= 0) add_writes(static_cast<std::size_t>(q));
  }
}

void Builder::plan_releases() {
  // The last instruction reading each computed node.
  const std::size_t n_ins = alg_.instructions.size();
  std::vector<int> last_use(n_, -1);
  for (std::size_t q = 0; q < n_ins; ++q) {
    const auto p = static_cast<std::size_t>(value_of_[q]);
    if (alg_.instructions[q].kind == Instruction::Kind::kOutput) {
      if (!is_leaf_[p]) last_use[p] = static_cast<int>(q);
      continue;
    }
    for (int d : dep_pos_[p])
      if (d >= 0 && !is_leaf_[static_cast<std::size_t>(d)])
        last_use[static_cast<std::size_t>(d)] = static_cast<int>(q);
  }
  release_begin_.assign(n_ins + 1, 0);
  for (std::size_t p = 0; p < n_; ++p)
    if (last_use[p] >= 0) ++release_begin_[static_cast<std::size_t>(last_use[p]) + 1];
  for (std::size_t q = 0; q < n_ins; ++q) release_begin_[q + 1] += release_begin_[q];
  std::vector<int> fill(release_begin_.begin(), release_begin_.end() - 1);
  release_list_.resize(static_cast<std::size_t>(release_begin_[n_ins]));
  // By increasing instruction of the released node, so slots are freed in a fixed order.
  for (std::size_t q = 0; q < n_ins; ++q) {
    if (alg_.instructions[q].kind != Instruction::Kind::kCompute) continue;
    const auto p = static_cast<std::size_t>(value_of_[q]);
    if (last_use[p] >= 0)
      release_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(last_use[p])]++)] =
          static_cast<int>(p);
  }
}

void Builder::assign_slots(bool reuse_slots) {
  slot_of_.assign(n_, -1);
  std::priority_queue<int, std::vector<int>, std::greater<>> free_slots;
  for (std::size_t q = 0; q < alg_.instructions.size(); ++q) {
    Instruction& ins = alg_.instructions[q];
    const int p = value_of_[q];
    if (ins.kind == Instruction::Kind::kOutput) {
      ins.arg[0] = operand(p);
    } else {
      const auto& deps = dep_pos_[static_cast<std::size_t>(p)];
      for (std::size_t a = 0; a < 2; ++a)
        if (deps[a] >= 0) ins.arg[a] = operand(deps[a]);
    }
    if (reuse_slots)
      for (int r = release_begin_[q]; r < release_begin_[q + 1]; ++r)
        free_slots.push(
            slot_of_[static_cast<std::size_t>(release_list_[static_cast<std::size_t>(r)])]);
    if (ins.kind == Instruction::Kind::kCompute) {
      int s;
      if (reuse_slots && !free_slots.empty()) {
        s = free_slots.top();
        free_slots.pop();
      } else {
        s = alg_.work_size++;
      }
      slot_of_[static_cast<std::size_t>(p)] = s;
      ins.dest = s;
    }
  }
}

}  // namespace

Algorithm Algorithm::build(const std::vector<std::vector<Expr>>& inputs,
                           const std::vector<std::vector<Expr>>& outputs, bool reuse_slots,
                           const std::vector<std::string>& output_names) {
  const std::unordered_map<const Node*, Operand> input_of = input_operands(inputs);
  std::vector<Expr> roots;
  for (const auto& out : outputs) roots.insert(roots.end(), out.begin(), out.end());
  const TopologicalOrder order = TopologicalOrder::of(roots);
  Builder b(order);
  b.classify(input_of, outputs, output_names);
  b.plan_writes(outputs);
  b.emit_instructions();
  b.plan_releases();
  b.assign_slots(reuse_slots);
  return b.take();
}

}  // namespace rmpc::codegen
