// The sparse LDL^T behind Ipopt's MA27 interface. Ipopt calls these with HSL's MA27 argument
// lists (every argument by pointer, Fortran 1-based indices). They keep no state of their own:
// the ordering lives in IKEEP, the symbolic analysis and the factors in the IW and A arrays
// Ipopt allocates from the sizes MA27AD returns, so several Ipopt solvers may run at once.
// The names are our own: libipopt exports ma27*_ stubs that a same-named routine could meet.
#include <HSLLoader.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <vector>

#include "ldl_kernel.h"
#include "rmpc/solver/sparse_ldl.h"

namespace rmpc::solver {
namespace {

constexpr int kMagic0 = 0x726d7063;  // "rmpc"
constexpr int kMagic1 = 0x6c646c21;  // "ldl!"
constexpr int kHeader = 8;           // magic0, magic1, n, nz, id, nnz_c, nnz_l, spare

std::atomic<int> g_next_id{1};

// AMD orderings by sparsity pattern. Ipopt calls MA27AD at the start of every solve, with the
// same pattern each time for a given problem; AMD costs more than a whole numeric factorization,
// so it runs once per pattern. The last few patterns are kept (a program may alternate problems).
class OrderCache {
 public:
  // Writes the ordering of (irn, icn) into perm; false if AMD fails.
  bool order(int n, int nz, const int* irn, const int* icn, int* perm) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : entries_)
      if (e.n == n && e.irn.size() == static_cast<std::size_t>(nz) &&
          std::equal(e.irn.begin(), e.irn.end(), irn) &&
          std::equal(e.icn.begin(), e.icn.end(), icn)) {
        std::copy(e.perm.begin(), e.perm.end(), perm);
        return true;
      }
    Entry e{n, std::vector<int>(irn, irn + nz), std::vector<int>(icn, icn + nz),
            std::vector<int>(static_cast<std::size_t>(n))};
    if (!ldl::order(n, nz, irn, icn, true, e.perm.data())) return false;
    std::copy(e.perm.begin(), e.perm.end(), perm);
    if (entries_.size() == kCapacity) entries_.erase(entries_.begin());
    entries_.push_back(std::move(e));
    return true;
  }

 private:
  static constexpr std::size_t kCapacity = 8;
  struct Entry {
    int n;
    std::vector<int> irn, icn, perm;
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

OrderCache g_orders;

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
  std::vector<int> work(static_cast<std::size_t>(6 * n + 1));
  int nnz_c = 0, nnz_l = 0;
  ldl::count(n, nz, irn, icn, true, ikeep, work.data(), nnz_c, nnz_l);
  s = {n, nz, nnz_c, nnz_l};
  const std::int64_t need = kHeader + s.ints();
  if (liw < need) {
    info[0] = -3;  // Ipopt grows IW to INFO(2) and calls again
    info[1] = static_cast<int>(need);
    return false;
  }
  ldl::analyse(s, irn, icn, true, ikeep, ldl::layout(s, iw + kHeader));
  iw[0] = kMagic0;
  iw[1] = kMagic1;
  iw[2] = n;
  iw[3] = nz;
  iw[4] = id;
  iw[5] = nnz_c;
  iw[6] = nnz_l;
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
  std::vector<int> perm(static_cast<std::size_t>(n));
  if (!g_orders.order(n, nz, irn, icn, perm.data())) {
    info[0] = *iflag = -1;
    return;
  }
  std::vector<int> work(static_cast<std::size_t>(6 * n + 1));
  int nnz_c = 0, nnz_l = 0;
  ldl::count(n, nz, irn, icn, true, perm.data(), work.data(), nnz_c, nnz_l);
  std::copy(perm.begin(), perm.end(), ikeep);
  ikeep[n] = g_next_id.fetch_add(1);  // IKEEP has 3N entries: room for the id and a flag
  ikeep[n + 1] = 0;                   // pivots delayed since
  ikeep[n + 2] = 0;                   // 1 once the quasi-definite order replaced AMD's
  const ldl::Sizes s{n, nz, nnz_c, nnz_l};
  info[4] = ceil5(nz + s.reals());      // Ipopt allocates LA = max(NZ, 5 INFO(5))
  info[5] = ceil5(kHeader + s.ints());  // and LIW = 5 INFO(6)
  *nsteps = 1;
  *iflag = 0;
  *ops = 2.0 * nnz_l + n;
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
  auto r = ldl::factor(s, ldl::layout(s, iw + kHeader), ldl::layout(s, a + nz), a, cntl[0]);
  // A vanished pivot is delayed. A zero diagonal met first (a constraint row before its
  // variables) switches to the quasi-definite order, once; one lost to cancellation moves to the
  // end of the order. Both are kept in IKEEP (3N entries: perm, id, delays, quasi-definite)
  // for the rest of this analysis, and the factorization starts again.
  while (r.singular_at >= 0) {
    if (r.zero_diagonal_pivot && ikeep[n + 2] == 0 && ikeep[n + 1] == 0) {
      std::vector<double> diag(static_cast<std::size_t>(n));
      std::vector<int> flags(static_cast<std::size_t>(n));
      ldl::zero_diagonals(n, nz, irn, icn, true, a, diag.data(), flags.data());
      if (!ldl::order(n, nz, irn, icn, true, ikeep, flags.data())) break;
      ikeep[n + 2] = 1;
    } else if (ikeep[n + 1] < ldl::kMaxDelays) {
      ldl::delay(n, ikeep, r.singular_at);
      ++ikeep[n + 1];
    } else {
      break;
    }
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
  const ldl::Sizes s{*N, iw[3], iw[5], iw[6]};
  // No refinement here: Ipopt refines every solve against the full primal-dual system
  // (PDFullSpaceSolver, min_refinement_steps 1), which recovers the same digits.
  ldl::solve(s, ldl::layout(s, iw + kHeader), ldl::layout(s, a + s.nz), rhs, false);
}

}  // namespace

void register_sparse_ldl_with_ipopt() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27ad, &ma27bd, &ma27cd, &ma27id); });
}

}  // namespace rmpc::solver
