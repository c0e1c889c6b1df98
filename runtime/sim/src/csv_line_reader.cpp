#include "csv_line_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace rmpc::sim {
namespace {

// The status of `path`, refused unless it is a regular file no larger than max_bytes (a device
// such as /dev/zero would be read forever).
void check_is_small_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return;  // opening it says why
  const std::string name = path.string();
  if (std::filesystem::is_directory(status))
    throw std::runtime_error(fmt::format("{}: cannot read: is a directory", name));
  if (!std::filesystem::is_regular_file(status))
    throw std::runtime_error(fmt::format("{}: cannot read: not a regular file", name));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw std::runtime_error(
        fmt::format("{}: {} bytes, larger than the limit of {} bytes for this kind of file", name,
                    size, max_bytes));
}

}  // namespace

std::string quoted(std::string_view text) {
  constexpr std::size_t kShown = 40;
  std::string out = "'";
  for (const char c : text.substr(0, kShown)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  if (text.size() > kShown) out += "...";
  return out + "'";
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0;;) {
    const std::size_t end = line.find(sep, begin);
    fields.push_back(line.substr(begin, end == std::string_view::npos ? end : end - begin));
    if (end == std::string_view::npos) return fields;
    begin = end + 1;
  }
}

CsvLineReader::CsvLineReader(const std::filesystem::path& path, std::uintmax_t max_bytes)
    : path_(path), max_bytes_(max_bytes) {
  check_is_small_regular_file(path, max_bytes);
  errno = 0;
  in_.open(path, std::ios::binary);
  if (!in_)
    fail_file(fmt::format("cannot open: {}", errno != 0 ? std::strerror(errno) : "unknown error"));
}

bool CsvLineReader::next() {
  if (!std::getline(in_, line_)) {
    if (in_.bad()) fail_file("cannot read the file");
    return false;
  }
  ++number_;
  // The size was checked on opening; this keeps a file that grows meanwhile from hanging us.
  bytes_ += line_.size() + 1;
  if (bytes_ > max_bytes_)
    fail(fmt::format("the file is larger than the limit of {} bytes for this kind of file",
                     max_bytes_));
  if (in_.eof())
    fail("the last line has no line end: the file is truncated (rmpc ends every line)");
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  return true;
}

void CsvLineReader::fail(std::string_view what) const {
  throw std::runtime_error(fmt::format("{}:{}: {}", path_.string(), number_, what));
}

void CsvLineReader::fail_file(std::string_view what) const {
  throw std::runtime_error(fmt::format("{}: {}", path_.string(), what));
}

std::vector<std::string_view> CsvLineReader::cells(std::size_t columns) const {
  const auto n = static_cast<std::size_t>(std::count(line_.begin(), line_.end(), ',')) + 1;
  if (n != columns)
    fail(fmt::format("{} values, the header has {} columns (truncated?)", n, columns));
  return split(line_, ',');
}

std::vector<std::string_view> CsvLineReader::fields(std::string_view text, char sep,
                                                    std::size_t max_fields) const {
  const auto n = static_cast<std::size_t>(std::count(text.begin(), text.end(), sep)) + 1;
  if (n > max_fields)
    fail(fmt::format("{} fields separated by '{}', more than the {} this line can have", n, sep,
                     max_fields));
  return split(text, sep);
}

double CsvLineReader::number_in(std::string_view text, std::string_view label,
                                const config::PlausibleRange& range, bool infinite_allowed) const {
  if (infinite_allowed && text == "inf") return std::numeric_limits<double>::infinity();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  // from_chars also reads "nan" and "infinity": refused below, as is what overflows a double.
  const auto expected = [&] {
    return fmt::format("expected one in {}{}", range.describe(),
                       infinite_allowed ? ", or inf" : "");
  };
  if (text.empty() || ec == std::errc::invalid_argument || end != text.data() + text.size())
    fail(fmt::format("{}: {} is not a number, {}", label, quoted(text), expected()));
  if (ec != std::errc() || !std::isfinite(v))
    fail(fmt::format("{}: {} is not a finite number, {}", label, quoted(text), expected()));
  if (!range.contains(v))
    fail(fmt::format("{}: {} is outside the plausible range {}", label, quoted(text),
                     range.describe()));
  return v;
}

std::int64_t CsvLineReader::integer_in(std::string_view text, std::string_view label,
                                       std::int64_t least, std::int64_t most) const {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < least ||
      v > most)
    fail(fmt::format("{}: {} is not an integer in [{}, {}]", label, quoted(text), least, most));
  return v;
}

std::uint64_t CsvLineReader::unsigned_integer(std::string_view text, std::string_view label) const {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size())
    fail(fmt::format("{}: {} is not an unsigned integer in [0, {}]", label, quoted(text),
                     std::numeric_limits<std::uint64_t>::max()));
  return v;
}

bool CsvLineReader::flag(std::string_view text, std::string_view label) const {
  if (text != "0" && text != "1") fail(fmt::format("{}: {} is not 0 or 1", label, quoted(text)));
  return text == "1";
}

}  // namespace rmpc::sim
