// KktCapture: while it lives, every matrix Ipopt factors through the sparse LDL^T's MA27
// interface is appended to a sink. It installs wrappers around the routines of
// rmpc::solver::sparse_ldl_ma27() with LSL_setMA27 and reinstalls the plain routines when it
// ends, so the solver library itself records nothing. One at a time, while one thread solves.
#pragma once

#include <vector>

namespace rmpc_test {

// A matrix Ipopt factors, as 0-based triplets (duplicates and both triangles, as Ipopt passes
// them), and the pivot tolerance it asked for.
struct KktMatrix {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  double pivtol = 0.0;
};

class KktCapture {
 public:
  // Throws std::logic_error while another KktCapture lives.
  explicit KktCapture(std::vector<KktMatrix>& sink);
  ~KktCapture();
  KktCapture(const KktCapture&) = delete;
  KktCapture& operator=(const KktCapture&) = delete;
};

}  // namespace rmpc_test
