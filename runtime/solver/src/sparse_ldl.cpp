#include "rmpc/solver/sparse_ldl.h"

#include <stdexcept>
#include <string>

#include "ldl_kernel.h"

namespace rmpc::solver {

SparseLdl::SparseLdl(int n, std::vector<int> rows, std::vector<int> cols)
    : n_(n), rows_(std::move(rows)), cols_(std::move(cols)) {
  if (n < 1 || rows_.size() != cols_.size())
    throw std::invalid_argument("SparseLdl: need n >= 1 and as many rows as columns");
  for (std::size_t k = 0; k < rows_.size(); ++k)
    if (rows_[k] < 0 || rows_[k] >= n || cols_[k] < 0 || cols_[k] >= n)
      throw std::invalid_argument("SparseLdl: triplet " + std::to_string(k) + " is outside " +
                                  std::to_string(n) + "x" + std::to_string(n));
  perm_.resize(static_cast<std::size_t>(n_));
  if (!ldl::order(n_, static_cast<int>(rows_.size()), rows_.data(), cols_.data(), false,
                  perm_.data()))
    throw std::runtime_error("SparseLdl: the fill-reducing ordering failed");
  analyse();
}

void SparseLdl::analyse() {
  const ldl::Sizes s = ldl::count(n_, static_cast<int>(rows_.size()), rows_.data(), cols_.data(),
                                  false, perm_.data());
  nnz_c_ = s.nnz_c;
  nnz_l_ = s.nnz_l;
  ints_.assign(static_cast<std::size_t>(s.ints()), 0);
  reals_.assign(static_cast<std::size_t>(s.reals()), 0.0);
  ldl::analyse(s, rows_.data(), cols_.data(), false, perm_.data(), ldl::layout(s, ints_.data()));
}

SparseLdl::Factorization SparseLdl::factor(const std::vector<double>& values, double pivtol) {
  if (values.size() != rows_.size())
    throw std::invalid_argument("SparseLdl::factor: " + std::to_string(values.size()) +
                                " values for " + std::to_string(rows_.size()) + " triplets");
  auto run = [&] {
    const ldl::Sizes s{n_, static_cast<int>(rows_.size()), nnz_c_, nnz_l_};
    return ldl::factor(s, ldl::layout(s, ints_.data()), ldl::layout(s, reals_.data()),
                       values.data(), pivtol);
  };
  auto r = run();
  while (r.singular_at >= 0 &&
         ldl::reorder(r, n_, static_cast<int>(rows_.size()), rows_.data(), cols_.data(), false,
                      values.data(), perm_.data(), delays_, quasi_definite_)) {
    analyse();
    r = run();
  }
  return {r.singular_at >= 0, r.negative};
}

void SparseLdl::solve(std::vector<double>& b, bool refine) const {
  if (static_cast<int>(b.size()) != n_)
    throw std::invalid_argument("SparseLdl::solve: right-hand side of the wrong size");
  const ldl::Sizes s{n_, static_cast<int>(rows_.size()), nnz_c_, nnz_l_};
  // The kernel's views are non-const; the solve only reads the integer storage.
  ldl::solve(s, ldl::layout(s, const_cast<int*>(ints_.data())), ldl::layout(s, reals_.data()),
             b.data(), refine);
}

int SparseLdl::nnz_l() const {
  return nnz_l_;
}

}  // namespace rmpc::solver
