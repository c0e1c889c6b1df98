// SolverPackage: the function table over one generated C solver package (see
// rmpc/nlp/package_source.h for what a package holds). Made from a package linked into the
// program with RMPC_SOLVER_PACKAGE(prefix), or from one loaded at run time (PackageLibrary).
// The runtime never sees the expression graph: only these pointers.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rmpc/solver/layout_block.h"

namespace rmpc::solver {

// The symbols of a package, as the generated C names them after its prefix.
struct PackageSymbols {
  using Eval = int (*)(const double** arg, double** res, double* w);
  using Size = int (*)(void);
  using Pattern = const int* (*)(int);
  struct Function {
    Eval eval = nullptr;
    Size work_size = nullptr;
    Pattern sparsity_in = nullptr;
    Pattern sparsity_out = nullptr;
  };
  Function f, grad_f, g, jac_g, hess_l, w0;
  const double* lbw = nullptr;
  const double* ubw = nullptr;
  const double* lbg = nullptr;
  const double* ubg = nullptr;
  // n_w, n_g, n_p, horizon, stage_w, stage_g, and the numbers of blocks of w, g and p
  const int* dims = nullptr;
  // Each vector's blocks: their names, and their offset, stride and size in turn.
  const char* const* w_block_names = nullptr;
  const int* w_blocks = nullptr;
  const char* const* g_block_names = nullptr;
  const int* g_blocks = nullptr;
  const char* const* p_block_names = nullptr;
  const int* p_blocks = nullptr;
};

// One generated function: its entry point, work size and the pattern of its (only) output.
struct PackageFunction {
  PackageSymbols::Eval eval = nullptr;
  int work_size = 0;
  int rows = 0, cols = 0;
  std::vector<int> colind, row;  // compressed columns of the output
  int nnz() const { return static_cast<int>(row.size()); }
  int n_in = 0;
};

class SolverPackage {
 public:
  // Checks that every symbol is present, that the dimensions agree and that every block lies
  // within its vector; throws std::invalid_argument naming the package and what is wrong.
  SolverPackage(std::string name, const PackageSymbols& symbols);

  const std::string& name() const { return name_; }
  int n_w() const { return n_w_; }
  int n_g() const { return n_g_; }
  int n_p() const { return n_p_; }
  int horizon() const { return horizon_; }
  int stage_w() const { return stage_w_; }
  int stage_g() const { return stage_g_; }
  const double* lbw() const { return lbw_; }
  const double* ubw() const { return ubw_; }
  const double* lbg() const { return lbg_; }
  const double* ubg() const { return ubg_; }
  // The named blocks of w, g and p (LayoutBlock), in their order in the vector.
  const std::vector<LayoutBlock>& w_blocks() const { return w_blocks_; }
  const std::vector<LayoutBlock>& g_blocks() const { return g_blocks_; }
  const std::vector<LayoutBlock>& p_blocks() const { return p_blocks_; }
  // The block of that name, e.g. w_block("u").at(0) is where u_0 starts. Throws
  // std::out_of_range naming the package and the block, and listing the blocks it has.
  const LayoutBlock& w_block(std::string_view name) const;
  const LayoutBlock& g_block(std::string_view name) const;
  const LayoutBlock& p_block(std::string_view name) const;

  const PackageFunction& f() const { return f_; }
  const PackageFunction& grad_f() const { return grad_f_; }
  const PackageFunction& g() const { return g_; }
  const PackageFunction& jac_g() const { return jac_g_; }
  const PackageFunction& hess_l() const { return hess_l_; }
  const PackageFunction& w0() const { return w0_; }
  // The largest work array any function needs.
  int max_work_size() const;

 private:
  std::string name_;
  int n_w_ = 0, n_g_ = 0, n_p_ = 0, horizon_ = 0, stage_w_ = 0, stage_g_ = 0;
  const double *lbw_ = nullptr, *ubw_ = nullptr, *lbg_ = nullptr, *ubg_ = nullptr;
  std::vector<LayoutBlock> w_blocks_, g_blocks_, p_blocks_;
  const LayoutBlock& block(const std::vector<LayoutBlock>& blocks, char vector,
                           std::string_view name) const;
  PackageFunction f_, grad_f_, g_, jac_g_, hess_l_, w0_;
};

}  // namespace rmpc::solver

#define RMPC_SOLVER_PACKAGE_FUNCTION(prefix, fn)                                                \
  ::rmpc::solver::PackageSymbols::Function {                                                    \
    &prefix##fn, &prefix##fn##_work_size, &prefix##fn##_sparsity_in, &prefix##fn##_sparsity_out \
  }

// The package whose C symbols start with prefix, linked into this program.
#define RMPC_SOLVER_PACKAGE(prefix)                                                                \
  ::rmpc::solver::SolverPackage(                                                                   \
      #prefix,                                                                                     \
      ::rmpc::solver::PackageSymbols{                                                              \
          RMPC_SOLVER_PACKAGE_FUNCTION(prefix, f), RMPC_SOLVER_PACKAGE_FUNCTION(prefix, grad_f),   \
          RMPC_SOLVER_PACKAGE_FUNCTION(prefix, g), RMPC_SOLVER_PACKAGE_FUNCTION(prefix, jac_g),    \
          RMPC_SOLVER_PACKAGE_FUNCTION(prefix, hess_l), RMPC_SOLVER_PACKAGE_FUNCTION(prefix, w0),  \
          prefix##lbw, prefix##ubw, prefix##lbg, prefix##ubg, prefix##dims, prefix##w_block_names, \
          prefix##w_blocks, prefix##g_block_names, prefix##g_blocks, prefix##p_block_names,        \
          prefix##p_blocks})
