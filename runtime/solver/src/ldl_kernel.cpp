#include "ldl_kernel.h"

#include <amd.h>
#include <camd.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rmpc::solver::ldl {

// ci gets nz slots although C has only nnz_c <= nz entries: the pattern is first laid out with
// its duplicates, then merged in place.
std::int64_t Sizes::ints() const {
  return 2LL * n + (n + 1) + nz + nz + 2LL * (n + 1) + 3LL * nnz_l + 4LL * n + std::max(nz, n);
}

std::int64_t Sizes::reals() const {
  return static_cast<std::int64_t>(nnz_c) + nnz_l + 5LL * n;
}

Symbolic layout(const Sizes& s, int* p) {
  Symbolic y;
  y.perm = p;
  y.pinv = y.perm + s.n;
  y.cp = y.pinv + s.n;
  y.ci = y.cp + s.n + 1;
  y.map = y.ci + s.nz;
  y.lp = y.map + s.nz;
  y.li = y.lp + s.n + 1;
  y.rp = y.li + s.nnz_l;
  y.rj = y.rp + s.n + 1;
  y.rpos = y.rj + s.nnz_l;
  y.scratch = y.rpos + s.nnz_l;
  return y;
}

Numeric layout(const Sizes& s, double* p) {
  Numeric m;
  m.cx = p;
  m.lx = m.cx + s.nnz_c;
  m.d = m.lx + s.nnz_l;
  m.y = m.d + s.n;
  m.x = m.y + s.n;
  m.b = m.x + s.n;
  m.r = m.b + s.n;
  return m;
}

bool order(int n, int nz, const int* irn, const int* jcn, bool one_based, int* perm,
           const int* zero_diagonal) {
  // AMD wants the pattern column by column; it symmetrises and ignores duplicates itself.
  // Runs once per sparsity pattern, so its own allocation here is outside the hot path.
  const int off = one_based ? 1 : 0;
  std::vector<int> ap(static_cast<std::size_t>(n) + 1, 0), ai(static_cast<std::size_t>(2 * nz));
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - off, c = jcn[k] - off;
    ++ap[static_cast<std::size_t>(c) + 1];
    if (r != c) ++ap[static_cast<std::size_t>(r) + 1];
  }
  for (int j = 0; j < n; ++j)
    ap[static_cast<std::size_t>(j) + 1] += ap[static_cast<std::size_t>(j)];
  std::vector<int> next(ap.begin(), ap.end() - 1);
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - off, c = jcn[k] - off;
    ai[static_cast<std::size_t>(next[static_cast<std::size_t>(c)]++)] = r;
    if (r != c) ai[static_cast<std::size_t>(next[static_cast<std::size_t>(r)]++)] = c;
  }
  if (zero_diagonal) {
    double control[CAMD_CONTROL], info[CAMD_INFO];
    camd_defaults(control);
    const int status = camd_order(n, ap.data(), ai.data(), perm, control, info, zero_diagonal);
    return status == CAMD_OK || status == CAMD_OK_BUT_JUMBLED;
  }
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  const int status = amd_order(n, ap.data(), ai.data(), perm, control, info);
  return status == AMD_OK || status == AMD_OK_BUT_JUMBLED;
}

namespace {

// Entry (r, c) of A lands in column max, row min of C = P A P'.
inline void permuted(int r, int c, const int* pinv, int& row, int& col) {
  const int i = pinv[r], j = pinv[c];
  row = std::min(i, j);
  col = std::max(i, j);
}

// Elimination tree and column counts of L from C's pattern (Liu's algorithm, as in LDL).
int etree(int n, const int* cp, const int* ci, int* parent, int* lnz, int* flag) {
  for (int k = 0; k < n; ++k) {
    parent[k] = -1;
    flag[k] = k;
    lnz[k] = 0;
    for (int p = cp[k]; p < cp[k + 1]; ++p)
      for (int i = ci[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++lnz[i];
        flag[i] = k;
      }
  }
  int total = 0;
  for (int k = 0; k < n; ++k) total += lnz[k];
  return total;
}

// C's pattern with duplicates merged, and the map from each triplet to its entry.
int build_c(int n, int nz, const int* irn, const int* jcn, int off, const int* pinv, int* cp,
            int* ci, int* map, int* mark, int* slot) {
  std::fill(cp, cp + n + 1, 0);
  for (int k = 0; k < nz; ++k) {
    int row, col;
    permuted(irn[k] - off, jcn[k] - off, pinv, row, col);
    ++cp[col + 1];
  }
  for (int j = 0; j < n; ++j) cp[j + 1] += cp[j];
  // First pass places every triplet (duplicates included) in its column.
  for (int j = 0; j < n; ++j) mark[j] = cp[j];
  for (int k = 0; k < nz; ++k) {
    int row, col;
    permuted(irn[k] - off, jcn[k] - off, pinv, row, col);
    map[k] = mark[col]++;
    ci[map[k]] = row;
  }
  // Second pass merges duplicates column by column (in place: the write position never passes
  // the read position) and sorts each column; slot[p] first holds the row, then the position.
  std::fill(mark, mark + n, -1);
  int out = 0;
  for (int j = 0; j < n; ++j) {
    const int begin = cp[j], end = cp[j + 1], first = out;
    for (int p = begin; p < end; ++p) {
      const int i = ci[p];
      if (mark[i] < first) {
        mark[i] = out;
        ci[out++] = i;
      }
      slot[p] = i;
    }
    cp[j] = first;
    std::sort(ci + first, ci + out);  // sorted rows keep the kernel's accesses regular
    for (int q = first; q < out; ++q) mark[ci[q]] = q;
    for (int p = begin; p < end; ++p) slot[p] = mark[slot[p]];
  }
  cp[n] = out;
  for (int k = 0; k < nz; ++k) map[k] = slot[map[k]];
  return out;
}

}  // namespace

Sizes count(int n, int nz, const int* irn, const int* jcn, bool one_based, const int* perm) {
  std::vector<int> work(static_cast<std::size_t>(6 * n + 1));
  int* pinv = work.data();
  int* cp = pinv + n;
  int* mark = cp + n + 1;
  int* parent = mark + n;
  int* lnz = parent + n;
  int* flag = lnz + n;
  std::vector<int> ci(static_cast<std::size_t>(std::max(nz, 1))), map(ci.size()), slot(ci.size());
  for (int k = 0; k < n; ++k) pinv[perm[k]] = k;
  Sizes s{n, nz, 0, 0};
  s.nnz_c = build_c(n, nz, irn, jcn, one_based ? 1 : 0, pinv, cp, ci.data(), map.data(), mark,
                    slot.data());
  s.nnz_l = etree(n, cp, ci.data(), parent, lnz, flag);
  return s;
}

void analyse(const Sizes& s, const int* irn, const int* jcn, bool one_based, const int* perm,
             const Symbolic& y) {
  const int n = s.n;
  int* parent = y.scratch;
  int* lnz = parent + n;
  int* flag = lnz + n;
  int* next = flag + n;
  std::copy(perm, perm + n, y.perm);
  for (int k = 0; k < n; ++k) y.pinv[y.perm[k]] = k;
  build_c(n, s.nz, irn, jcn, one_based ? 1 : 0, y.pinv, y.cp, y.ci, y.map, flag, next + n);
  etree(n, y.cp, y.ci, parent, lnz, flag);
  y.lp[0] = 0;
  for (int k = 0; k < n; ++k) y.lp[k + 1] = y.lp[k] + lnz[k];
  // Row k of L is the set of nodes met walking up the tree from C's entries of column k; k
  // grows, so every column receives its rows in ascending order.
  std::copy(y.lp, y.lp + n, next);
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (int p = y.cp[k]; p < y.cp[k + 1]; ++p)
      for (int i = y.ci[p]; i < k && flag[i] != k; i = parent[i]) {
        y.li[next[i]++] = k;
        flag[i] = k;
      }
  }
  // The same pattern by rows (columns ascending: a topological order of the tree), with each
  // entry's position in the column storage.
  std::fill(y.rp, y.rp + n + 1, 0);
  for (int p = 0; p < s.nnz_l; ++p) ++y.rp[y.li[p] + 1];
  for (int k = 0; k < n; ++k) y.rp[k + 1] += y.rp[k];
  std::copy(y.rp, y.rp + n, next);
  for (int j = 0; j < n; ++j)
    for (int p = y.lp[j]; p < y.lp[j + 1]; ++p) {
      const int q = next[y.li[p]]++;
      y.rj[q] = j;
      y.rpos[q] = p;
    }
}

namespace {

// The largest |x[i]| of n values, NaNs skipped.
double largest_magnitude(int n, const double* x) {
  int i = 0;
  double m = 0.0;
#if defined(__SSE2__)
  const __m128d sign = _mm_set1_pd(-0.0);
  __m128d a = _mm_setzero_pd(), b = a;
  for (; i + 4 <= n; i += 4) {  // maxpd(v, a): v where v > a, else a (a NaN in v leaves a)
    a = _mm_max_pd(_mm_andnot_pd(sign, _mm_loadu_pd(x + i)), a);
    b = _mm_max_pd(_mm_andnot_pd(sign, _mm_loadu_pd(x + i + 2)), b);
  }
  double lanes[2];
  _mm_storeu_pd(lanes, _mm_max_pd(a, b));
  m = std::max(lanes[0], lanes[1]);
#endif
  for (; i < n; ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

// The largest magnitude in each row and column of C (its upper triangle stands for both).
void row_column_magnitudes(int n, const Symbolic& y, const double* cx, double* amax) {
  std::fill(amax, amax + n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int p = y.cp[j]; p < y.cp[j + 1]; ++p) {
      const double v = std::abs(cx[p]);
      amax[j] = std::max(amax[j], v);
      amax[y.ci[p]] = std::max(amax[y.ci[p]], v);
    }
}

}  // namespace

Result factor(const Sizes& s, const Symbolic& y, const Numeric& m, const double* a, double pivtol) {
  const int n = s.n;
  std::fill(m.cx, m.cx + s.nnz_c, 0.0);
  for (int k = 0; k < s.nz; ++k) m.cx[y.map[k]] += a[k];
  // The pivot test asks for the largest magnitude in pivot k's row and column (amax) only of a
  // pivot within pivtol eps of the largest magnitude of all, cmax >= amax[k]: amax is made for
  // every row the first time one is, and otherwise not at all.
  const double cmax = largest_magnitude(s.nnz_c, m.cx);
  double* amax = m.x;
  bool have_amax = false;
  Result r;
  std::fill(m.y, m.y + n, 0.0);
  for (int k = 0; k < n; ++k) {
    // Up-looking: row k of L solves L(0:k, 0:k) y = C(0:k, k), over its precomputed pattern.
    for (int p = y.cp[k]; p < y.cp[k + 1]; ++p) m.y[y.ci[p]] += m.cx[p];
    double dk = m.y[k], gross = std::abs(dk);
    m.y[k] = 0.0;
    for (int q = y.rp[k]; q < y.rp[k + 1]; ++q) {
      const int i = y.rj[q], end = y.rpos[q];
      const double yi = m.y[i];
      m.y[i] = 0.0;
      for (int p = y.lp[i]; p < end; ++p) m.y[y.li[p]] -= m.lx[p] * yi;
      const double lki = yi / m.d[i];
      dk -= lki * yi;
      gross += std::abs(lki * yi);
      m.lx[end] = lki;
    }
    m.d[k] = dk;
    bool small = !std::isfinite(dk) || std::abs(dk) <= std::max(DBL_MIN, DBL_EPSILON * gross);
    if (!small && std::abs(dk) <= pivtol * DBL_EPSILON * cmax) {
      if (!have_amax) row_column_magnitudes(n, y, m.cx, amax);
      have_amax = true;
      small = std::abs(dk) <= pivtol * DBL_EPSILON * amax[k];
    }
    if (small) {
      r.singular_at = k;
      r.zero_diagonal_pivot =
          y.cp[k] == y.cp[k + 1] || y.ci[y.cp[k + 1] - 1] != k || m.cx[y.cp[k + 1] - 1] == 0.0;
      std::fill(m.y, m.y + n, 0.0);
      return r;
    }
    if (dk < 0) ++r.negative;
  }
  return r;
}

namespace {

// x <- A^-1 x in the permuted order, with the factors.
void substitute(int n, const Symbolic& y, const Numeric& m, double* x) {
  for (int j = 0; j < n; ++j)
    for (int p = y.lp[j]; p < y.lp[j + 1]; ++p) x[y.li[p]] -= m.lx[p] * x[j];
  for (int j = 0; j < n; ++j) x[j] /= m.d[j];
  for (int j = n - 1; j >= 0; --j)
    for (int p = y.lp[j]; p < y.lp[j + 1]; ++p) x[j] -= m.lx[p] * x[y.li[p]];
}

}  // namespace

void solve(const Sizes& s, const Symbolic& y, const Numeric& m, double* b, bool refine) {
  const int n = s.n;
  double* x = m.x;
  for (int k = 0; k < n; ++k) x[k] = m.b[k] = b[y.perm[k]];
  substitute(n, y, m, x);
  if (!refine) {
    for (int k = 0; k < n; ++k) b[y.perm[k]] = x[k];
    return;
  }
  // One step of iterative refinement against C (its upper triangle stands for both): without
  // pivoting, late interior-point systems lose digits that this recovers at the cost of a
  // product and a substitution.
  double* r = m.r;
  for (int k = 0; k < n; ++k) r[k] = m.b[k];
  for (int j = 0; j < n; ++j)
    for (int p = y.cp[j]; p < y.cp[j + 1]; ++p) {
      const int i = y.ci[p];
      r[i] -= m.cx[p] * x[j];
      if (i != j) r[j] -= m.cx[p] * x[i];
    }
  substitute(n, y, m, r);
  for (int k = 0; k < n; ++k) b[y.perm[k]] = x[k] + r[k];
}

bool reorder(const Result& r, int n, int nz, const int* irn, const int* jcn, bool one_based,
             const double* a, int* perm, int& delays, int& quasi_definite) {
  if (r.zero_diagonal_pivot && quasi_definite == 0 && delays == 0) {
    // Flag the nodes whose diagonal sums to zero, and order them last.
    const int off = one_based ? 1 : 0;
    std::vector<double> diag(static_cast<std::size_t>(n), 0.0);
    for (int k = 0; k < nz; ++k)
      if (irn[k] == jcn[k]) diag[static_cast<std::size_t>(irn[k] - off)] += a[k];
    std::vector<int> flags(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < flags.size(); ++i) flags[i] = diag[i] == 0.0 ? 1 : 0;
    if (!order(n, nz, irn, jcn, one_based, perm, flags.data())) return false;
    quasi_definite = 1;
    return true;
  }
  if (delays >= kMaxDelays) return false;
  std::rotate(perm + r.singular_at, perm + r.singular_at + 1, perm + n);
  ++delays;
  return true;
}

}  // namespace rmpc::solver::ldl
