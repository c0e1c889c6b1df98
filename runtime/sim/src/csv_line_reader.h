// CsvLineReader: a CSV file that rmpc wrote, read back line by line as data a program wrote:
// every cell must be what the writer can write (a finite number in its plausible range, 0 or 1
// for a flag), and every error names the file, the line, the column and the text found.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/config/plausible_range.h"

namespace rmpc::sim {

class CsvLineReader {
 public:
  // Throws std::runtime_error naming the file when it is not a regular file (a directory, a
  // device such as /dev/zero, a pipe), is larger than max_bytes or cannot be opened.
  explicit CsvLineReader(const std::filesystem::path& path,
                         std::uintmax_t max_bytes = config::limits::kMaxRunBytes);

  // Moves to the next line (without its line end); false at the end of the file. A last line
  // without its line end is refused: the writer ends every line, so the file was cut there.
  bool next();
  const std::string& line() const { return line_; }
  int line_number() const { return number_; }
  const std::filesystem::path& path() const { return path_; }

  // "<file>:<line>: what" and "<file>: what".
  [[noreturn]] void fail(std::string_view what) const;
  [[noreturn]] void fail_file(std::string_view what) const;

  // The line's comma-separated cells, which must be `columns` many; they view line().
  std::vector<std::string_view> cells(std::size_t columns) const;
  // The fields of `text` (a part of line()) between `sep`s, at most max_fields of them: they are
  // counted before they are split, so that a line of separators is refused without the memory.
  std::vector<std::string_view> fields(std::string_view text, char sep,
                                       std::size_t max_fields) const;

  // One cell (`label` says which: "column t", "key dt"). A finite number in `range`; with
  // infinite_allowed, also "inf" (+infinity, as the writer writes it).
  double number_in(std::string_view text, std::string_view label,
                   const config::PlausibleRange& range, bool infinite_allowed = false) const;
  // A decimal integer in [least, most].
  std::int64_t integer_in(std::string_view text, std::string_view label, std::int64_t least,
                          std::int64_t most) const;
  // A decimal unsigned integer (any 64-bit value).
  std::uint64_t unsigned_integer(std::string_view text, std::string_view label) const;
  // 0 or 1.
  bool flag(std::string_view text, std::string_view label) const;

 private:
  std::filesystem::path path_;
  std::uintmax_t max_bytes_;
  std::ifstream in_;
  std::string line_;
  std::uintmax_t bytes_ = 0;
  int number_ = 0;
};

// The most columns a CSV file of rmpc has: a run of the most objects.
inline constexpr std::size_t kMaxCsvColumns =
    17 + 4 * static_cast<std::size_t>(config::limits::kMaxObjects);

// `text` between quotes for a message: control bytes escaped, long text cut.
std::string quoted(std::string_view text);

// The fields of `line` between `sep`s (one field for a line without one).
std::vector<std::string_view> split(std::string_view line, char sep);

}  // namespace rmpc::sim
