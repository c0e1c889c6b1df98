// The sparse LDL^T kernel behind SparseLdl and the MA27 interface: an up-looking factorization
// without pivoting over a fill-reducing (AMD) symmetric permutation, on storage the caller
// owns, so the MA27 shim can keep everything in the arrays Ipopt hands it and nothing is
// allocated after the analysis. Private to rmpc::solver.
#pragma once

#include <cstdint>

namespace rmpc::solver::ldl {

// Sizes of the integer and real storage of one factorization.
struct Sizes {
  int n = 0, nz = 0;  // dimension, input triplets (duplicates and both triangles allowed)
  int nnz_c = 0;      // distinct entries of the permuted upper triangle (with the diagonal)
  int nnz_l = 0;      // strictly lower entries of L
  std::int64_t ints() const;
  std::int64_t reals() const;  // excluding the nz input values
};

// Integer storage: permutation, the permuted matrix's pattern, the triplet map, L's pattern by
// columns and by rows, and scratch; all views into one caller-owned array.
struct Symbolic {
  int* perm;     // perm[k]: original index of pivot k
  int* pinv;     // pinv[i]: pivot position of original index i
  int* cp;       // n + 1: columns of C = upper(P A P')
  int* ci;       // nnz_c used, nz reserved
  int* map;      // nz: triplet -> its entry of C
  int* lp;       // n + 1: columns of L
  int* li;       // nnz_l: row indices, ascending in each column
  int* rp;       // n + 1: rows of L
  int* rj;       // nnz_l: column indices, ascending in each row
  int* rpos;     // nnz_l: where L(k, rj[q]) sits in li and the values
  int* scratch;  // 4n + max(nz, n): work for the analysis only
};
Symbolic layout(const Sizes& s, int* ints);

// Real storage: C's values, L, D and four work vectors.
struct Numeric {
  double* cx;  // nnz_c
  double* lx;  // nnz_l
  double* d;   // n
  double* y;   // n
  double* x;   // n
  double* b;   // n
  double* r;   // n
};
Numeric layout(const Sizes& s, double* reals);

// The AMD ordering of the pattern of (irn, jcn), 1-based as in MA27 when one_based; writes perm.
// With zero_diagonal (n flags) it is CAMD's instead, every flagged node after all others: the
// quasi-definite order (primal variables, then constraints) under which a KKT matrix whose
// Hessian block is positive definite needs no pivoting. Returns false if the ordering fails.
bool order(int n, int nz, const int* irn, const int* jcn, bool one_based, int* perm,
           const int* zero_diagonal = nullptr);

// The sizes of the analysis for a given ordering: nnz_c and nnz_l counted (allocates its work;
// the analysis itself, in caller-owned storage, then allocates nothing).
Sizes count(int n, int nz, const int* irn, const int* jcn, bool one_based, const int* perm);

// Fills the pattern of C, the triplet map and L's structure, by columns and by rows, so that the
// numeric factorization follows precomputed lists (sizes.nnz_c, nnz_l set by count).
void analyse(const Sizes& sizes, const int* irn, const int* jcn, bool one_based, const int* perm,
             const Symbolic& sym);

struct Result {
  int negative = 0;      // negative entries of D: the inertia's negative count (Sylvester)
  int singular_at = -1;  // first pivot found singular, -1 if none
  bool zero_diagonal_pivot = false;  // ... and that pivot's own diagonal entry was zero
};

inline constexpr int kMaxDelays = 4;

// After a factorization of the values a failed (r.singular_at >= 0), changes perm for the next
// attempt. A zero diagonal met first, before any delay (a constraint row before its variables),
// switches to the quasi-definite order, once. A pivot lost to cancellation is delayed: moved to
// the end of the order, where its node meets the Schur complement of all others, which vanishes
// only if the matrix is singular; at most kMaxDelays. delays and quasi_definite count what was
// done to this analysis. Returns false when nothing is left to try: the matrix is singular.
bool reorder(const Result& r, int n, int nz, const int* irn, const int* jcn, bool one_based,
             const double* a, int* perm, int& delays, int& quasi_definite);

// Numeric factorization of the matrix with triplet values a. A pivot is singular when it is not
// finite or |d_k| <= max(DBL_MIN, pivtol * eps * max|C(k, :)|, eps * g_k), g_k the sum of the
// magnitudes that made d_k: below that, cancellation has left no correct digit.
Result factor(const Sizes& sizes, const Symbolic& sym, const Numeric& num, const double* a,
              double pivtol);

// Overwrites b with the solution of A x = b, with one step of iterative refinement if refine.
void solve(const Sizes& sizes, const Symbolic& sym, const Numeric& num, double* b, bool refine);

}  // namespace rmpc::solver::ldl
