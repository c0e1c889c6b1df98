// SparseLdl: a sparse symmetric indefinite LDL^T factorization for Ipopt's augmented systems.
// The fill-reducing ordering (SuiteSparse's AMD) and the symbolic analysis are done once per
// sparsity pattern; each numeric factorization follows the precomputed pattern and allocates
// nothing. No pivoting: the AMD order of Ipopt's systems needs none, except that a pivot can
// vanish. A zero diagonal (a constraint row) met before its variables switches the analysis,
// once, to CAMD's order with those rows last: the quasi-definite order in which, once Ipopt's
// inertia correction has made the Hessian block positive definite, every pivot is nonzero. A
// pivot lost to cancellation (late in a solve the barrier terms span sixteen orders of magnitude)
// is delayed to the end of the order, at most 4 times per analysis. A pivot that is then still
// not finite, or vanishes against its row (scaled by the pivot tolerance) or against the terms
// that made it, is reported as singular, as MA27 reports a rank-deficient matrix. The negative
// entries of D give the inertia (Sylvester's law of inertia). The same kernel runs behind Ipopt's
// MA27 interface (register_sparse_ldl_with_ipopt).
#pragma once

#include <vector>

namespace rmpc::solver {

class SparseLdl {
 public:
  // The pattern of a symmetric n x n matrix as 0-based triplets; duplicates are summed and
  // entries of either triangle stand for both. Throws std::invalid_argument on bad indices.
  SparseLdl(int n, std::vector<int> rows, std::vector<int> cols);

  struct Factorization {
    bool singular = false;
    int negative_eigenvalues = 0;  // meaningful when not singular
  };
  // values[k] belongs to triplet k. pivtol plays the role of MA27's CNTL(1).
  Factorization factor(const std::vector<double>& values, double pivtol = 1e-8);
  // Solves A x = b in place with the last successful factorization; refine adds one step of
  // iterative refinement (Ipopt, which refines on its own, solves without).
  void solve(std::vector<double>& b, bool refine = true) const;

  int n() const { return n_; }
  int nnz_l() const;                              // strictly lower entries of L: the fill
  int delayed_pivots() const { return delays_; }  // pivots lost to cancellation, delayed

 private:
  void analyse();

  int n_;
  int delays_ = 0;
  int quasi_definite_ = 0;
  std::vector<int> rows_, cols_, perm_, ints_;
  mutable std::vector<double> reals_;
  int nnz_c_ = 0, nnz_l_ = 0;
};

// Registers the sparse LDL^T as Ipopt's MA27 (LSL_setMA27), so that `linear_solver ma27`
// selects it; idempotent. NlpSolver does this for the option value "rmpc_ldl".
void register_sparse_ldl_with_ipopt();

// What passes through the MA27 interface, process-wide, for benchmarks and diagnostics.
struct Ma27Calls {
  long long factorizations = 0;  // MA27BD calls that reached the numeric factorization
  long long solves = 0;          // MA27CD calls
};
Ma27Calls ma27_calls();

// The MA27 routines that register_sparse_ldl_with_ipopt installs, with HSL's argument lists
// (ipfint is int), for a program that installs wrappers around them with LSL_setMA27: the tests
// and the benchmarks record the matrices Ipopt factors so.
struct Ma27Routines {
  void (*ad)(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep,
             int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl, int* info, double* ops);
  void (*bd)(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
             int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
  void (*cd)(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs,
             int* iw1, int* nsteps, int* icntl, double* cntl);
  void (*id)(int* icntl, double* cntl);
};
Ma27Routines sparse_ldl_ma27();

}  // namespace rmpc::solver
