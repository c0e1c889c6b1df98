#include "rmpc/solver/solver_package.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace rmpc::solver {
namespace {

PackageFunction load(const std::string& package, const char* name,
                     const PackageSymbols::Function& s, int n_in) {
  const std::string who = "solver package '" + package + "': function '" + name + "'";
  if (!s.eval || !s.work_size || !s.sparsity_in || !s.sparsity_out)
    throw std::invalid_argument(who + " is missing");
  PackageFunction f;
  f.eval = s.eval;
  f.work_size = s.work_size();
  f.n_in = n_in;
  const int* sp = s.sparsity_out(0);
  if (!sp || s.sparsity_out(1)) throw std::invalid_argument(who + " must have one output");
  for (int i = 0; i < n_in; ++i)
    if (!s.sparsity_in(i))
      throw std::invalid_argument(who + " must have " + std::to_string(n_in) + " inputs");
  f.rows = sp[0];
  f.cols = sp[1];
  f.colind.assign(sp + 2, sp + 3 + f.cols);
  f.row.assign(sp + 3 + f.cols, sp + 3 + f.cols + f.colind.back());
  return f;
}

// The blocks of one vector of n elements from the package's tables, each checked to lie within it.
std::vector<LayoutBlock> load_blocks(const std::string& package, char vector, int count,
                                     const char* const* names, const int* table, int n,
                                     int horizon) {
  const std::string who = "solver package '" + package + "': " + std::string(1, vector);
  if (count < 0 || count > n) throw std::invalid_argument(who + " has a bad number of blocks");
  std::vector<LayoutBlock> blocks;
  for (int b = 0; b < count; ++b) {
    if (!names[b])
      throw std::invalid_argument(who + " block " + std::to_string(b) + " has no name");
    const std::ptrdiff_t row = std::ptrdiff_t{3} * b;  // offset, stride, size
    LayoutBlock block{vector, std::string(names[b], strnlen(names[b], 256)), table[row],
                      table[row + 1], table[row + 2]};
    block.stages = block.stride > 0 ? horizon : 1;
    const long last = static_cast<long>(block.offset) +
                      static_cast<long>(block.stride) * (block.stages - 1) + block.size;
    if (block.offset < 0 || block.stride < 0 || block.size < 1 || last > n)
      throw std::invalid_argument(who + " block '" + block.name + "' lies outside " +
                                  std::string(1, vector));
    blocks.push_back(std::move(block));
  }
  return blocks;
}

}  // namespace

SolverPackage::SolverPackage(std::string name, const PackageSymbols& s) : name_(std::move(name)) {
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("solver package '" + name_ + "': " + why);
  };
  if (!s.lbw || !s.ubw || !s.lbg || !s.ubg || !s.dims || !s.w_block_names || !s.w_blocks ||
      !s.g_block_names || !s.g_blocks || !s.p_block_names || !s.p_blocks)
    fail("bounds, dimensions or layout missing");
  n_w_ = s.dims[0];
  n_g_ = s.dims[1];
  n_p_ = s.dims[2];
  horizon_ = s.dims[3];
  stage_w_ = s.dims[4];
  stage_g_ = s.dims[5];
  lbw_ = s.lbw;
  ubw_ = s.ubw;
  lbg_ = s.lbg;
  ubg_ = s.ubg;
  f_ = load(name_, "f", s.f, 2);
  grad_f_ = load(name_, "grad_f", s.grad_f, 2);
  g_ = load(name_, "g", s.g, 2);
  jac_g_ = load(name_, "jac_g", s.jac_g, 2);
  hess_l_ = load(name_, "hess_l", s.hess_l, 4);
  w0_ = load(name_, "w0", s.w0, 1);
  auto dims = [&](const PackageFunction& f, const char* what, int rows, int cols) {
    if (f.rows != rows || f.cols != cols)
      fail(std::string(what) + " is " + std::to_string(f.rows) + "x" + std::to_string(f.cols) +
           ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
  };
  dims(f_, "f", 1, 1);
  dims(grad_f_, "grad_f", n_w_, 1);
  dims(g_, "g", n_g_, 1);
  dims(jac_g_, "jac_g", n_g_, n_w_);
  dims(hess_l_, "hess_l", n_w_, n_w_);
  dims(w0_, "w0", n_w_, 1);
  if (horizon_ < 1 || horizon_ * stage_w_ != n_w_ || horizon_ * stage_g_ != n_g_)
    fail("stage sizes do not match the horizon");
  w_blocks_ = load_blocks(name_, 'w', s.dims[6], s.w_block_names, s.w_blocks, n_w_, horizon_);
  g_blocks_ = load_blocks(name_, 'g', s.dims[7], s.g_block_names, s.g_blocks, n_g_, horizon_);
  p_blocks_ = load_blocks(name_, 'p', s.dims[8], s.p_block_names, s.p_blocks, n_p_, horizon_);
  for (int c = 0; c < n_w_; ++c)
    for (int k = hess_l_.colind[c]; k < hess_l_.colind[c + 1]; ++k)
      if (hess_l_.row[k] < c) fail("hess_l is not lower triangular");
}

const LayoutBlock& SolverPackage::block(const std::vector<LayoutBlock>& blocks, char vector,
                                        std::string_view name) const {
  std::string have;
  for (const auto& b : blocks) {
    if (b.name == name) return b;
    have += (have.empty() ? "" : ", ") + b.name;
  }
  throw std::out_of_range("solver package '" + name_ + "' has no " + std::string(1, vector) +
                          " block '" + std::string(name) + "' (it has " +
                          (have.empty() ? "none" : have) + ")");
}

const LayoutBlock& SolverPackage::w_block(std::string_view name) const {
  return block(w_blocks_, 'w', name);
}
const LayoutBlock& SolverPackage::g_block(std::string_view name) const {
  return block(g_blocks_, 'g', name);
}
const LayoutBlock& SolverPackage::p_block(std::string_view name) const {
  return block(p_blocks_, 'p', name);
}

int SolverPackage::max_work_size() const {
  return std::max({f_.work_size, grad_f_.work_size, g_.work_size, jac_g_.work_size,
                   hess_l_.work_size, w0_.work_size});
}

}  // namespace rmpc::solver
