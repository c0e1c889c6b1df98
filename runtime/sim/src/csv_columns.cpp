#include "rmpc/sim/csv_columns.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "csv_line_reader.h"

namespace rmpc::sim {
namespace {

// Any finite number: the range of a column that is read only to check it.
constexpr config::PlausibleRange kAnyNumber{-std::numeric_limits<double>::max(),
                                            std::numeric_limits<double>::max(), false, ""};

std::vector<std::string> read_header(CsvLineReader& in, std::string_view what) {
  if (!in.next()) in.fail_file(fmt::format("empty file (expected: {})", what));
  std::vector<std::string> header;
  for (std::string_view c : in.fields(in.line(), ',', kMaxCsvColumns)) {
    if (c.empty()) in.fail(fmt::format("column {} has no name", header.size() + 1));
    if (std::find(header.begin(), header.end(), c) != header.end())
      in.fail(fmt::format("column {} appears twice in the header", quoted(c)));
    header.emplace_back(c);
  }
  return header;
}

}  // namespace

std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& path,
                                                  const std::vector<CsvColumn>& columns,
                                                  std::string_view what) {
  CsvLineReader in(path);
  const std::vector<std::string> header = read_header(in, what);
  // Per column of the file: its range and whether +inf is allowed; the asked-for ones' index.
  std::vector<const CsvColumn*> spec(header.size(), nullptr);
  std::vector<std::size_t> at;
  for (const CsvColumn& c : columns) {
    const auto it = std::find(header.begin(), header.end(), c.name);
    if (it == header.end()) in.fail(fmt::format("no column '{}' ({})", c.name, what));
    at.push_back(static_cast<std::size_t>(it - header.begin()));
    spec[at.back()] = &c;
  }
  std::vector<std::vector<double>> values(columns.size());
  std::vector<double> row(header.size());
  while (in.next()) {
    const std::vector<std::string_view> f = in.cells(header.size());
    for (std::size_t c = 0; c < header.size(); ++c) {
      const std::string label = "column " + header[c];
      row[c] = spec[c] == nullptr
                   ? in.number_in(f[c], label, kAnyNumber)
                   : in.number_in(f[c], label, spec[c]->range, spec[c]->infinite_allowed);
    }
    for (std::size_t c = 0; c < columns.size(); ++c) values[c].push_back(row[at[c]]);
  }
  return values;
}

}  // namespace rmpc::sim
