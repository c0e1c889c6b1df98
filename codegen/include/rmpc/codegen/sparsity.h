// Sparsity: the structure of a matrix in compressed-column form (CCS), the layout the emitted C
// reports for every input and output and the one Ipopt's triplets are made from.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace rmpc::codegen {

class Sparsity {
 public:
  Sparsity() = default;  // 0 x 0
  // colind has cols + 1 entries; row indices strictly increase within each column.
  Sparsity(int rows, int cols, std::vector<int> colind, std::vector<int> row);

  static Sparsity dense(int rows, int cols = 1);
  static Sparsity lower_triangular(int n);  // dense lower triangle of an n x n matrix
  // From (row, col) pairs in any order; duplicates are merged.
  static Sparsity from_triplets(int rows, int cols, const std::vector<std::pair<int, int>>& rc);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int nnz() const { return static_cast<int>(row_.size()); }
  bool is_dense() const { return nnz() == rows_ * cols_; }
  bool is_lower_triangular() const;
  const std::vector<int>& colind() const { return colind_; }
  const std::vector<int>& row() const { return row_; }

  // Position of (r, c) among the nonzeros, or -1 when it is structurally zero.
  int find(int r, int c) const;
  // (row, col) of each nonzero, in storage order.
  std::vector<std::pair<int, int>> triplets() const;
  // The layout of the emitted C: rows, cols, colind[cols + 1], row[nnz].
  std::vector<int> compressed() const;

  bool operator==(const Sparsity&) const = default;

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<int> colind_{0};
  std::vector<int> row_;
};

}  // namespace rmpc::codegen
