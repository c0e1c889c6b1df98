// The sparse LDL^T behind Ipopt's MA27 interface. Ipopt calls these with HSL's MA27 argument
// lists (every argument by pointer, Fortran 1-based indices). The ordering of a solve lives in
// IKEEP, its symbolic analysis and factors in the IW and A arrays Ipopt allocates from the sizes
// MA27AD returns; the only shared state is the cache of analyses per pattern (immutable entries
// behind a mutex) and call counters, so several Ipopt solvers may run at once.
// The names are our own: libipopt exports ma27*_ stubs that a same-named routine could meet.
#include <HSLLoader.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <type_traits>
#include <vector>

#include "ldl_kernel.h"
#include "rmpc/solver/sparse_ldl.h"

namespace rmpc::solver {
namespace {

constexpr int kMagic0 = 0x726d7063;  // "rmpc"
constexpr int kMagic1 = 0x6c646c21;  // "ldl!"
constexpr int kHeader = 8;           // magic0, magic1, n, nz, id, nnz_c, nnz_l, spare

std::atomic<int> g_next_id{1};
std::atomic<long long> g_factorizations{0}, g_solves{0};

// The analysis of each sparsity pattern: AMD's ordering and the symbolic factorization over it.
// Ipopt calls MA27AD at the start of every solve, with the same pattern each time for a given
// problem; the ordering alone costs more than a numeric factorization, the symbolic analysis
// about as much, which matters most to warm solves of one or two iterations. So both are made
// once per pattern and copied into the arrays of each solve. The last few patterns are kept (a
// program may alternate problems); entries are immutable and shared, so threads may use them.
struct Analysis {
  int n = 0;
  std::vector<int> irn, icn, perm;
  ldl::Sizes sizes;
  std::vector<int> symbolic;  // ldl::layout's integer storage for perm
};

class AnalysisCache {
 public:
  // The analysis of (irn, icn), made if new; nullptr if AMD fails.
  std::shared_ptr<const Analysis> get(int n, int nz, const int* irn, const int* icn) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& e : entries_)
      if (e->n == n && e->irn.size() == static_cast<std::size_t>(nz) &&
          std::equal(e->irn.begin(), e->irn.end(), irn) &&
          std::equal(e->icn.begin(), e->icn.end(), icn))
        return e;
    auto e = std::make_shared<Analysis>();
    e->n = n;
    e->irn.assign(irn, irn + nz);
    e->icn.assign(icn, icn + nz);
    e->perm.resize(static_cast<std::size_t>(n));
    if (!ldl::order(n, nz, irn, icn, true, e->perm.data())) return nullptr;
    e->sizes = ldl::count(n, nz, irn, icn, true, e->perm.data());
    e->symbolic.resize(static_cast<std::size_t>(e->sizes.ints()));
    ldl::analyse(e->sizes, irn, icn, true, e->perm.data(),
                 ldl::layout(e->sizes, e->symbolic.data()));
    if (entries_.size() == kCapacity) entries_.erase(entries_.begin());
    entries_.push_back(e);
    return e;
  }

 private:
  static constexpr std::size_t kCapacity = 8;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const Analysis>> entries_;
};

AnalysisCache g_analyses;

int ceil5(std::int64_t v) {
  return static_cast<int>((v + 4) / 5) + 1;
}

// (Re)builds the symbolic analysis in IW when it is not already there for this ordering.
bool ensure_symbolic(int n, int nz, const int* irn, const int* icn, int* iw, int liw,
                     const int* ikeep, int* info, ldl::Sizes& s) {
  const int id = ikeep[n];
  if (liw >= kHeader && iw[0] == kMagic0 && iw[1] == kMagic1 && iw[2] == n && iw[3] == nz &&
      iw[4] == id) {
    s = {n, nz, iw[5], iw[6]};
    return true;
  }
  // AMD's order, untouched by delays: the cached analysis. Otherwise a new one.
  std::shared_ptr<const Analysis> cached;
  if (ikeep[n + 1] == 0 && ikeep[n + 2] == 0) {
    cached = g_analyses.get(n, nz, irn, icn);
    if (cached && !std::equal(cached->perm.begin(), cached->perm.end(), ikeep)) cached = nullptr;
  }
  if (cached) {
    s = cached->sizes;
  } else {
    s = ldl::count(n, nz, irn, icn, true, ikeep);
  }
  const std::int64_t need = kHeader + s.ints();
  if (liw < need) {
    info[0] = -3;  // Ipopt grows IW to INFO(2) and calls again
    info[1] = static_cast<int>(need);
    return false;
  }
  if (cached)
    std::copy(cached->symbolic.begin(), cached->symbolic.end(), iw + kHeader);
  else
    ldl::analyse(s, irn, icn, true, ikeep, ldl::layout(s, iw + kHeader));
  iw[0] = kMagic0;
  iw[1] = kMagic1;
  iw[2] = n;
  iw[3] = nz;
  iw[4] = id;
  iw[5] = s.nnz_c;
  iw[6] = s.nnz_l;
  iw[7] = 0;
  return true;
}

void ma27id(ipfint* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;  // MA27's default pivot tolerance; Ipopt sets its own before factorising
}

void ma27ad(ipfint* N, ipfint* NZ, const ipfint* irn, const ipfint* icn, ipfint* iw, ipfint* liw,
            ipfint* ikeep, ipfint* /*iw1*/, ipfint* nsteps, ipfint* iflag, ipfint* /*icntl*/,
            double* /*cntl*/, ipfint* info, double* ops) {
  const int n = *N, nz = *NZ;
  std::fill(info, info + 20, 0);
  for (int k = 0; k < nz; ++k)
    if (irn[k] < 1 || irn[k] > n || icn[k] < 1 || icn[k] > n) {
      info[0] = *iflag = -1;  // MA27: N or NZ out of range
      return;
    }
  const auto analysis = g_analyses.get(n, nz, irn, icn);
  if (!analysis) {
    info[0] = *iflag = -1;
    return;
  }
  std::copy(analysis->perm.begin(), analysis->perm.end(), ikeep);
  ikeep[n] = g_next_id.fetch_add(1);  // IKEEP has 3N entries: room for the id and two counts
  ikeep[n + 1] = 0;                   // pivots delayed since
  ikeep[n + 2] = 0;                   // 1 once the quasi-definite order replaced AMD's
  const ldl::Sizes& s = analysis->sizes;
  info[4] = ceil5(nz + s.reals());      // Ipopt allocates LA = max(NZ, 5 INFO(5))
  info[5] = ceil5(kHeader + s.ints());  // and LIW = 5 INFO(6)
  *nsteps = 1;
  *iflag = 0;
  *ops = 2.0 * s.nnz_l + n;
  (void)iw;
  (void)liw;
}

void ma27bd(ipfint* N, ipfint* NZ, const ipfint* irn, const ipfint* icn, double* a, ipfint* la,
            ipfint* iw, ipfint* liw, ipfint* ikeep, ipfint* nsteps, ipfint* maxfrt, ipfint* /*iw1*/,
            ipfint* /*icntl*/, double* cntl, ipfint* info) {
  const int n = *N, nz = *NZ;
  std::fill(info, info + 20, 0);
  ldl::Sizes s;
  if (!ensure_symbolic(n, nz, irn, icn, iw, *liw, ikeep, info, s)) return;
  if (*la < nz + s.reals()) {
    info[0] = -4;  // Ipopt grows A to INFO(2) and calls again
    info[1] = static_cast<int>(nz + s.reals());
    return;
  }
  g_factorizations.fetch_add(1, std::memory_order_relaxed);
  auto r = ldl::factor(s, ldl::layout(s, iw + kHeader), ldl::layout(s, a + nz), a, cntl[0]);
  // A vanished pivot is delayed (ldl::reorder), in IKEEP (3N entries: perm, id, delays,
  // quasi-definite) for the rest of this analysis, and the factorization starts again.
  while (r.singular_at >= 0 &&
         ldl::reorder(r, n, nz, irn, icn, true, a, ikeep, ikeep[n + 1], ikeep[n + 2])) {
    ikeep[n] = g_next_id.fetch_add(1);
    if (!ensure_symbolic(n, nz, irn, icn, iw, *liw, ikeep, info, s)) return;
    if (*la < nz + s.reals()) {
      info[0] = -4;
      info[1] = static_cast<int>(nz + s.reals());
      return;
    }
    r = ldl::factor(s, ldl::layout(s, iw + kHeader), ldl::layout(s, a + nz), a, cntl[0]);
  }
  *maxfrt = std::max(1, n);
  *nsteps = 1;
  if (r.singular_at >= 0) {
    info[0] = 3;  // MA27's warning for a rank-deficient matrix: Ipopt then perturbs it
    info[1] = r.singular_at;
    return;
  }
  info[14] = r.negative;  // INFO(15): negative eigenvalues
}

void ma27cd(ipfint* N, double* a, ipfint* /*la*/, ipfint* iw, ipfint* /*liw*/, double* /*w*/,
            ipfint* /*maxfrt*/, double* rhs, ipfint* /*iw1*/, ipfint* /*nsteps*/, ipfint* /*icntl*/,
            double* /*cntl*/) {
  g_solves.fetch_add(1, std::memory_order_relaxed);
  const ldl::Sizes s{*N, iw[3], iw[5], iw[6]};
  // No refinement here: Ipopt refines against the full primal-dual system (PDFullSpaceSolver)
  // whenever the residual asks for it, which recovers the same digits.
  ldl::solve(s, ldl::layout(s, iw + kHeader), ldl::layout(s, a + s.nz), rhs, false);
}

}  // namespace

void register_sparse_ldl_with_ipopt() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27ad, &ma27bd, &ma27cd, &ma27id); });
}

Ma27Calls ma27_calls() {
  return {g_factorizations.load(), g_solves.load()};
}

Ma27Routines sparse_ldl_ma27() {
  static_assert(std::is_same_v<ipfint, int>, "Ma27Routines spells Ipopt's Fortran integer int");
  return {&ma27ad, &ma27bd, &ma27cd, &ma27id};
}

}  // namespace rmpc::solver
