#include "kkt_capture.h"

#include <HSLLoader.h>

#include <stdexcept>
#include <utility>

#include "rmpc/solver/sparse_ldl.h"

namespace rmpc_test {
namespace {

std::vector<KktMatrix>* g_sink = nullptr;

// MA27BD, recording its matrix when the call reached the numeric factorization (a call that
// asks Ipopt for larger arrays first factors nothing, and Ipopt repeats it).
void capturing_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw,
                      int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl,
                      double* cntl, int* info) {
  KktMatrix m{*n, std::vector<int>(irn, irn + *nz), std::vector<int>(icn, icn + *nz),
              std::vector<double>(a, a + *nz), cntl[0]};
  const long long before = rmpc::solver::ma27_calls().factorizations;
  rmpc::solver::sparse_ldl_ma27().bd(n, nz, irn, icn, a, la, iw, liw, ikeep, nsteps, maxfrt, iw1,
                                     icntl, cntl, info);
  if (rmpc::solver::ma27_calls().factorizations == before) return;
  for (int& r : m.rows) --r;
  for (int& c : m.cols) --c;
  g_sink->push_back(std::move(m));
}

void install(const rmpc::solver::Ma27Routines& r) {
  LSL_setMA27(r.ad, r.bd, r.cd, r.id);
}

}  // namespace

KktCapture::KktCapture(std::vector<KktMatrix>& sink) {
  if (g_sink) throw std::logic_error("KktCapture: another capture is active");
  // Registered first, so that a later registration (NlpSolver's) finds it done and keeps the
  // wrappers.
  rmpc::solver::register_sparse_ldl_with_ipopt();
  g_sink = &sink;
  rmpc::solver::Ma27Routines r = rmpc::solver::sparse_ldl_ma27();
  r.bd = &capturing_ma27bd;
  install(r);
}

KktCapture::~KktCapture() {
  install(rmpc::solver::sparse_ldl_ma27());
  g_sink = nullptr;
}

}  // namespace rmpc_test
