#include "rmpc/codegen/sparsity.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rmpc::codegen {

Sparsity::Sparsity(int rows, int cols, std::vector<int> colind, std::vector<int> row)
    : rows_(rows), cols_(cols), colind_(std::move(colind)), row_(std::move(row)) {
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("Sparsity " + std::to_string(rows) + "x" + std::to_string(cols) +
                                ": " + why);
  };
  if (rows < 0 || cols < 0) fail("negative dimension");
  if (static_cast<int>(colind_.size()) != cols + 1) fail("colind must have cols + 1 entries");
  if (colind_.front() != 0 || colind_.back() != static_cast<int>(row_.size()))
    fail("colind must start at 0 and end at nnz");
  for (int c = 0; c < cols; ++c) {
    if (colind_[c] > colind_[c + 1]) fail("colind decreases at column " + std::to_string(c));
    for (int k = colind_[c]; k < colind_[c + 1]; ++k) {
      if (row_[k] < 0 || row_[k] >= rows)
        fail("row index out of range in column " + std::to_string(c));
      if (k > colind_[c] && row_[k] <= row_[k - 1])
        fail("row indices must increase within column " + std::to_string(c));
    }
  }
}

Sparsity Sparsity::dense(int rows, int cols) {
  std::vector<int> colind(static_cast<std::size_t>(cols) + 1), row;
  row.reserve(static_cast<std::size_t>(rows) * cols);
  for (int c = 0; c < cols; ++c) {
    colind[c + 1] = colind[c] + rows;
    for (int r = 0; r < rows; ++r) row.push_back(r);
  }
  return Sparsity(rows, cols, std::move(colind), std::move(row));
}

Sparsity Sparsity::lower_triangular(int n) {
  std::vector<std::pair<int, int>> rc;
  for (int c = 0; c < n; ++c)
    for (int r = c; r < n; ++r) rc.emplace_back(r, c);
  return from_triplets(n, n, rc);
}

Sparsity Sparsity::from_triplets(int rows, int cols, const std::vector<std::pair<int, int>>& rc) {
  std::vector<std::pair<int, int>> cr;
  cr.reserve(rc.size());
  for (auto [r, c] : rc) {
    if (r < 0 || r >= rows || c < 0 || c >= cols)
      throw std::invalid_argument("Sparsity::from_triplets: entry (" + std::to_string(r) + ", " +
                                  std::to_string(c) + ") outside " + std::to_string(rows) + "x" +
                                  std::to_string(cols));
    cr.emplace_back(c, r);
  }
  std::sort(cr.begin(), cr.end());
  cr.erase(std::unique(cr.begin(), cr.end()), cr.end());
  std::vector<int> colind(static_cast<std::size_t>(cols) + 1, 0), row;
  row.reserve(cr.size());
  for (auto [c, r] : cr) {
    ++colind[c + 1];
    row.push_back(r);
  }
  for (int c = 0; c < cols; ++c) colind[c + 1] += colind[c];
  return Sparsity(rows, cols, std::move(colind), std::move(row));
}

bool Sparsity::is_lower_triangular() const {
  for (int c = 0; c < cols_; ++c)
    for (int k = colind_[c]; k < colind_[c + 1]; ++k)
      if (row_[k] < c) return false;
  return true;
}

int Sparsity::find(int r, int c) const {
  if (r < 0 || r >= rows_ || c < 0 || c >= cols_) return -1;
  auto first = row_.begin() + colind_[c], last = row_.begin() + colind_[c + 1];
  auto it = std::lower_bound(first, last, r);
  return it != last && *it == r ? static_cast<int>(it - row_.begin()) : -1;
}

std::vector<std::pair<int, int>> Sparsity::triplets() const {
  std::vector<std::pair<int, int>> rc;
  rc.reserve(row_.size());
  for (int c = 0; c < cols_; ++c)
    for (int k = colind_[c]; k < colind_[c + 1]; ++k) rc.emplace_back(row_[k], c);
  return rc;
}

std::vector<int> Sparsity::compressed() const {
  std::vector<int> out{rows_, cols_};
  out.insert(out.end(), colind_.begin(), colind_.end());
  out.insert(out.end(), row_.begin(), row_.end());
  return out;
}

}  // namespace rmpc::codegen
