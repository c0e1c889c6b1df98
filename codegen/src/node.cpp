#include "node.h"

#include <bit>
#include <cstring>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace rmpc::codegen {
namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t combine(std::uint64_t seed, std::uint64_t v) {
  return mix(seed ^ mix(v));
}

// What makes a node unique: its operation and operand nodes, or a constant's bit pattern.
struct Key {
  Op op;
  std::uint64_t bits;  // constant value bits; 0 otherwise
  const Node* a;
  const Node* b;
  bool operator==(const Key&) const = default;
};

struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = combine(static_cast<std::uint64_t>(k.op), k.bits);
    h = combine(h, reinterpret_cast<std::uintptr_t>(k.a));
    return static_cast<std::size_t>(combine(h, reinterpret_cast<std::uintptr_t>(k.b)));
  }
};

Key key_of(const Node& n) {
  return {n.op(), n.op() == Op::kConstant ? std::bit_cast<std::uint64_t>(n.value()) : 0, n.dep(0),
          n.dep(1)};
}

// The interning table. Entries are weak: a node lives as long as some Expr refers to it, and
// leaves the table when it dies. Deliberately never destroyed, so that Exprs with static storage
// duration can still die safely at exit.
struct Table {
  std::mutex mutex;
  std::unordered_map<Key, std::weak_ptr<const Node>, KeyHash> map;
  std::uint64_t next_id = 0;
};

Table& table() {
  static Table* t = new Table;  // NOLINT: intentionally leaked, see above
  return *t;
}

// Destroying a long chain recursively would overflow the stack; operands of a dying node are
// queued and released one at a time instead. The queue lives on the stack of the outermost
// deleter: a thread_local vector would be destroyed before Exprs with static storage duration,
// which would then push into a dead vector at exit.
thread_local std::vector<Node::Ptr>* t_pending = nullptr;

}  // namespace

struct NodeDeleter {
  void operator()(const Node* n) const {
    if (n->op() != Op::kSymbol) {
      Table& t = table();
      std::lock_guard lock(t.mutex);
      auto it = t.map.find(key_of(*n));
      // The entry may already name a newer node made after this one started dying.
      if (it != t.map.end() && it->second.expired()) t.map.erase(it);
    }
    auto* m = const_cast<Node*>(n);
    if (t_pending) {  // an outer deleter is draining: hand the operands to it
      for (auto& d : m->deps_)
        if (d) t_pending->push_back(std::move(d));
      delete m;
      return;
    }
    // Outermost: operands that die with this node queue their own operands here.
    std::vector<Node::Ptr> pending;
    t_pending = &pending;
    delete m;
    while (!pending.empty()) {
      Node::Ptr p = std::move(pending.back());
      pending.pop_back();
      p.reset();
    }
    t_pending = nullptr;
  }
};

Node::Node(Op op, double value, std::unique_ptr<const std::string> name, Ptr a, Ptr b)
    : op_(op), value_(value), name_(std::move(name)), deps_{std::move(a), std::move(b)} {
  std::uint64_t h = combine(0x5eed, static_cast<std::uint64_t>(op));
  if (op == Op::kConstant) h = combine(h, std::bit_cast<std::uint64_t>(value));
  if (op == Op::kSymbol) h = combine(h, std::hash<std::string>{}(*name_));
  for (const auto& d : deps_)
    if (d) h = combine(h, d->hash());
  hash_ = h;
  id_ = 0;
}

Node::~Node() = default;

Expr Node::constant(double value) {
  Table& t = table();
  const Key key{Op::kConstant, std::bit_cast<std::uint64_t>(value), nullptr, nullptr};
  std::lock_guard lock(t.mutex);
  auto& slot = t.map[key];
  if (Ptr p = slot.lock()) return wrap(std::move(p));
  auto* n = new Node(Op::kConstant, value, nullptr, nullptr, nullptr);
  n->id_ = t.next_id++;
  Ptr p(n, NodeDeleter{});
  slot = p;
  return wrap(std::move(p));
}

Expr Node::symbol(std::string name) {
  auto* n = new Node(Op::kSymbol, 0.0, std::make_unique<const std::string>(std::move(name)),
                     nullptr, nullptr);
  Table& t = table();
  {
    std::lock_guard lock(t.mutex);
    n->id_ = t.next_id++;
  }
  return wrap(Ptr(n, NodeDeleter{}));
}

Expr Node::intern(Op op, const Expr& a, const Expr& b) {
  const bool binary = info(op).arity == 2;
  const Key key{op, 0, ptr(a).get(), binary ? ptr(b).get() : nullptr};
  Table& t = table();
  std::lock_guard lock(t.mutex);
  auto& slot = t.map[key];
  if (Ptr p = slot.lock()) return wrap(std::move(p));
  auto* n = new Node(op, 0.0, nullptr, ptr(a), binary ? ptr(b) : nullptr);
  n->id_ = t.next_id++;
  Ptr p(n, NodeDeleter{});
  slot = p;
  return wrap(std::move(p));
}

}  // namespace rmpc::codegen
