// package_eval: one call of a generated package function, with its own output and work arrays,
// for tests that compare a function's values. The arrays start as NaN, so an output the function
// does not write shows; a non-zero return is a test failure.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "rmpc/solver/solver_package.h"

namespace rmpc_test {

// fn's output (its nnz() values, in its pattern's order) at the arguments args (one pointer per
// input, in order).
inline std::vector<double> eval(const rmpc::solver::PackageFunction& fn,
                                std::vector<const double*> args) {
  std::vector<double> out(static_cast<std::size_t>(fn.nnz()), NAN);
  std::vector<double> w(static_cast<std::size_t>(std::max(1, fn.work_size)), NAN);
  double* res[1] = {out.data()};
  if (fn.eval(args.data(), res, w.data()) != 0)
    throw std::runtime_error("a package function returned non-zero");
  return out;
}

}  // namespace rmpc_test
