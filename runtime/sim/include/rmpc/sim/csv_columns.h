// read_csv_columns: the named columns of a CSV file that rmpc wrote with a header line (such as
// the validator's dense trajectory), every cell a finite number: in its column's range where the
// column is asked for, and "inf" only where that column allows it.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/config/plausible_range.h"

namespace rmpc::sim {

struct CsvColumn {
  std::string name;
  config::PlausibleRange range;
  bool infinite_allowed = false;  // "inf" (+infinity) too
};

// One vector of numbers per column asked for, in the file's order of rows (none when it has no
// rows). Throws std::runtime_error naming the file (and line, and column): not a regular file or
// larger than config::limits::kMaxRunBytes, missing or empty (`what` says what it should be), a
// header with an unnamed or repeated column, a missing column, a row of another length, a cell
// that is not a finite number or is outside its column's range, a last line cut.
std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& path,
                                                  const std::vector<CsvColumn>& columns,
                                                  std::string_view what);

}  // namespace rmpc::sim
