// The node behind an Expr. Private to the library: users see only Expr.
// A node is immutable once made; it is unique per (op, operands) or per constant value while it
// is alive, which the interning table in node.cpp guarantees.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "rmpc/codegen/expr.h"

namespace rmpc::codegen {

class Node {
 public:
  using Ptr = std::shared_ptr<const Node>;

  static Expr constant(double value);
  static Expr symbol(std::string name);
  // The unique node op(a, b); no simplification here (Expr::make does that).
  static Expr intern(Op op, const Expr& a, const Expr& b);

  static const Ptr& ptr(const Expr& e) { return e.node_; }
  static Expr wrap(Ptr p) { return Expr(std::move(p)); }

  Op op() const { return op_; }
  double value() const { return value_; }
  const std::string& name() const { return *name_; }
  const Node* dep(int i) const { return deps_[static_cast<std::size_t>(i)].get(); }
  const Ptr& dep_ptr(int i) const { return deps_[static_cast<std::size_t>(i)]; }
  std::uint64_t id() const { return id_; }
  std::uint64_t hash() const { return hash_; }

  Node(Op op, double value, std::unique_ptr<const std::string> name, Ptr a, Ptr b);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

 private:
  friend struct NodeDeleter;
  Op op_;
  double value_ = 0.0;
  std::unique_ptr<const std::string> name_;  // symbols only
  std::array<Ptr, 2> deps_;
  std::uint64_t id_;
  std::uint64_t hash_;
};

// Canonical order of operands and of anything else that must not depend on addresses:
// structural hash first, creation order to break ties.
inline bool canonical_less(const Node* a, const Node* b) {
  return a->hash() != b->hash() ? a->hash() < b->hash() : a->id() < b->id();
}

}  // namespace rmpc::codegen
