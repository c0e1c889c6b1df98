// CasADi 3.7.2's generated C for the reference problem paper-rmpc (default arm, N = 20), as the
// benchmarks compare against it: the instructions of its SX Functions (inputs, outputs and
// constants included) and nanoseconds per call of its generated C, measured on this kind of
// machine at instance 0's solution with solver_benchmark's timing loop, both compiled with -O3.
// CasADi is no dependency of the project, so these are constants. The targets are 0.8 of its
// time for the three large callbacks; f and grad_f have none.
#pragma once

#include <array>

namespace rmpc::bench {

struct CasadiReference {
  const char* function;
  int instructions;  // SX instructions of CasADi's Function
  double ns;         // its generated C, ns per call
  double target_ns;  // ours at most this; 0: no target
};

inline constexpr std::array<CasadiReference, 5> kCasadiReference{{
    {"f", 325, 22, 0},
    {"grad_f", 327, 48, 0},
    {"g", 1770, 1142, 915},
    {"jac_g", 2362, 1499, 1200},
    {"hess_l", 5305, 1488, 1190},
}};

}  // namespace rmpc::bench
