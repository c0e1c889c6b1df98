// LinearSolver: the linear solver Ipopt factorises the KKT systems with in the RMPC's solves.
#pragma once

#include <string_view>

namespace rmpc::control {

enum class LinearSolver {
  kRmpcLdl,  // the project's sparse LDL^T (rmpc/solver/sparse_ldl.h)
  kMumps,    // Ipopt's MUMPS, e.g. to compare
};

// The value of Ipopt's option linear_solver that selects it ("rmpc_ldl", "mumps").
constexpr std::string_view ipopt_name(LinearSolver s) {
  return s == LinearSolver::kMumps ? "mumps" : "rmpc_ldl";
}

}  // namespace rmpc::control
