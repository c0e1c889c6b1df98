// TOML reading helpers shared by the configuration loaders (the arm file, the simulator's scenario
// files): each check throws a ConfigError naming the file, the line and the dotted key, so every
// loader words its errors alike. Internal: it exposes toml++, so only targets that link toml++
// and fmt (privately) include it, through rmpc::config_toml_reader.
#pragma once

#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "rmpc/config/config_error.h"
#include "rmpc/config/joint_bounds.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/model/interval.h"

static_assert(TOML_EXCEPTIONS, "the loaders rely on toml::parse throwing toml::parse_error");

namespace rmpc::config::toml_reader {

using model::Interval;

inline int line_of(const toml::source_region& s) {
  return static_cast<int>(s.begin.line);
}
inline int line_of(const toml::node& n) {
  return line_of(n.source());
}

inline std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

inline std::string join(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

// A TOML table together with its dotted path ("" for the root), for the messages.
struct Table {
  const toml::table& t;
  std::string path;
};

// The checks, each throwing a ConfigError that names the file, the line and the key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(int line, std::string key, std::string message) const {
    throw ConfigError(file_, line, std::move(key), std::move(message));
  }

  // The text parsed as TOML; a syntax error is reported at its line.
  toml::table parse(std::string_view text) const {
    try {
      return toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
      fail(line_of(e.source()), "", fmt::format("TOML syntax error: {}", e.description()));
    }
  }

  // A table must hold exactly the expected keys; the first unknown key in the file is reported
  // (most likely a typo of an expected one, which is then also missing).
  void expect_keys(const Table& tb, std::initializer_list<std::string_view> keys) const {
    const toml::key* unknown = nullptr;
    for (auto&& [k, v] : tb.t) {
      bool known = false;
      for (std::string_view e : keys) known = known || k.str() == e;
      if (!known && (unknown == nullptr || line_of(k.source()) < line_of(unknown->source())))
        unknown = &k;
    }
    if (unknown == nullptr) return;
    std::string expected;
    for (std::string_view e : keys) expected += (expected.empty() ? "" : ", ") + std::string(e);
    fail(line_of(unknown->source()), join(tb.path, unknown->str()),
         fmt::format("unknown key (expected one of: {})", expected));
  }

  // A required key; a missing one is reported at the line of the table that should hold it.
  const toml::node& require(const Table& tb, std::string_view key, std::string_view what) const {
    const toml::node* n = tb.t.get(key);
    if (n == nullptr) fail(line_of(tb.t), join(tb.path, key), fmt::format("missing {}", what));
    return *n;
  }

  Table table(const Table& parent, std::string_view key) const {
    const toml::node& n = require(parent, key, "table");
    const std::string path = join(parent.path, key);
    if (!n.is_table()) fail(line_of(n), path, "expected a table, got " + type_name(n));
    return Table{*n.as_table(), path};
  }

  std::string string(const Table& tb, std::string_view key) const {
    const toml::node& n = require(tb, key, "key");
    const std::string path = join(tb.path, key);
    if (!n.is_string()) fail(line_of(n), path, "expected a string, got " + type_name(n));
    std::string s = n.as_string()->get();
    if (s.empty()) fail(line_of(n), path, "must not be empty");
    // TOML allows "\u0000"; every use of a string (a path, a C prefix) would cut it there.
    if (const auto nul = s.find('\0'); nul != std::string::npos)
      fail(line_of(n), path, fmt::format("holds a NUL character (at byte {})", nul));
    return s;
  }

  // A finite number; an integer is taken as the double it denotes.
  double number(const toml::node& n, const std::string& path) const {
    double v = 0.0;
    if (const auto* i = n.as_integer())
      v = static_cast<double>(i->get());
    else if (const auto* f = n.as_floating_point())
      v = f->get();
    else
      fail(line_of(n), path, "expected a number, got " + type_name(n));
    if (!std::isfinite(v)) fail(line_of(n), path, fmt::format("{} is not a finite number", v));
    return v;
  }

  double number(const Table& tb, std::string_view key) const {
    return number(require(tb, key, "key"), join(tb.path, key));
  }

  std::int64_t integer(const Table& tb, std::string_view key) const {
    const toml::node& n = require(tb, key, "key");
    const std::string path = join(tb.path, key);
    if (const auto* f = n.as_floating_point())
      fail(line_of(n), path,
           fmt::format("expected an integer, got the floating-point number {}", f->get()));
    if (!n.is_integer()) fail(line_of(n), path, "expected an integer, got " + type_name(n));
    return n.as_integer()->get();
  }

  // An array of exactly `names.size()` numbers; names say what the elements are.
  template <std::size_t N>
  std::array<double, N> numbers(const Table& tb, std::string_view key,
                                const std::array<std::string_view, N>& names) const {
    const toml::node& n = require(tb, key, "key");
    const std::string path = join(tb.path, key);
    std::string listing;
    for (std::string_view e : names) listing += (listing.empty() ? "" : ", ") + std::string(e);
    const std::string shape = fmt::format("an array of {} numbers [{}]", N, listing);
    if (!n.is_array())
      fail(line_of(n), path, fmt::format("expected {}, got {}", shape, type_name(n)));
    const toml::array& a = *n.as_array();
    if (a.size() != N)
      fail(line_of(n), path,
           fmt::format("expected {}, got {} element{}", shape, a.size(), a.size() == 1 ? "" : "s"));
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number(a[i], fmt::format("{}[{}]", path, i));
    return out;
  }

  Interval interval(const Table& tb, std::string_view key) const {
    const auto [lo, hi] = numbers<2>(tb, key, {"lower", "upper"});
    if (lo > hi)
      fail(line(tb, key), join(tb.path, key),
           fmt::format("lower bound {} is above upper bound {}", lo, hi));
    return Interval{lo, hi};
  }

  JointBounds joint_bounds(const Table& tb) const {
    expect_keys(tb, {"alpha", "beta", "gamma", "theta"});
    return JointBounds{interval(tb, "alpha"), interval(tb, "beta"), interval(tb, "gamma"),
                       interval(tb, "theta")};
  }

  // The line of a value already read (so known to be there), for checks of its value.
  static int line(const Table& tb, std::string_view key) { return line_of(*tb.t.get(key)); }

  void positive(const Table& tb, std::string_view key, double v) const {
    if (!(v > 0.0)) fail(line(tb, key), join(tb.path, key), fmt::format("{} is not positive", v));
  }
  void non_negative(const Table& tb, std::string_view key, double v) const {
    if (v < 0.0) fail(line(tb, key), join(tb.path, key), fmt::format("{} is negative", v));
  }
  // The elements of an array value already read, named <prefix>1, <prefix>2, ... (L1, c1, ...),
  // must be positive (strictly) or non-negative.
  template <std::size_t N>
  void check_elements(const Table& tb, std::string_view key, const std::array<double, N>& v,
                      std::string_view prefix, bool strictly) const {
    const toml::array& a = *tb.t.get(key)->as_array();
    for (std::size_t i = 0; i < N; ++i) {
      if (strictly ? v[i] > 0.0 : v[i] >= 0.0) continue;
      fail(line_of(*a.get(i)), fmt::format("{}[{}]", join(tb.path, key), i),
           fmt::format("{}{} = {} is {}", prefix, i + 1, v[i],
                       strictly ? "not positive" : "negative"));
    }
  }

  // The file as named in the messages.
  const std::string& file() const noexcept { return file_; }

  // An array of tables ([[key]] sections, or an empty array `key = []`), each with the path
  // key[i].
  std::vector<Table> tables(const Table& parent, std::string_view key) const {
    const toml::node& n = require(parent, key, "array of tables");
    const std::string path = join(parent.path, key);
    if (!n.is_array()) fail(line_of(n), path, "expected an array of tables, got " + type_name(n));
    std::vector<Table> out;
    const toml::array& a = *n.as_array();
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string element = fmt::format("{}[{}]", path, i);
      if (!a[i].is_table())
        fail(line_of(a[i]), element, "expected a table, got " + type_name(a[i]));
      out.push_back(Table{*a[i].as_table(), element});
    }
    return out;
  }

  // A number that may also be TOML's +inf (for "never"); nan and -inf are refused.
  double number_or_infinity(const Table& tb, std::string_view key) const {
    const toml::node& n = require(tb, key, "key");
    if (const auto* f = n.as_floating_point(); f != nullptr && std::isinf(f->get()) && f->get() > 0)
      return f->get();
    return number(n, join(tb.path, key));
  }

  // A range [min, max] of two numbers with min <= max.
  Interval range(const Table& tb, std::string_view key) const {
    const auto [lo, hi] = numbers<2>(tb, key, {"min", "max"});
    if (lo > hi)
      fail(line(tb, key), join(tb.path, key), fmt::format("min {} is above max {}", lo, hi));
    return Interval{lo, hi};
  }

  // An integer of at least `least` that fits an int.
  int integer_at_least(const Table& tb, std::string_view key, int least) const {
    const std::int64_t v = integer(tb, key);
    if (v < least) fail(line(tb, key), join(tb.path, key), fmt::format("{} is below {}", v, least));
    if (v > std::numeric_limits<int>::max())
      fail(line(tb, key), join(tb.path, key), fmt::format("{} is too large", v));
    return static_cast<int>(v);
  }

  // A non-negative integer, e.g. a seed.
  std::uint64_t unsigned_integer(const Table& tb, std::string_view key) const {
    const std::int64_t v = integer(tb, key);
    if (v < 0) fail(line(tb, key), join(tb.path, key), fmt::format("{} is negative", v));
    return static_cast<std::uint64_t>(v);
  }

  // A value already read must lie in its plausible range; the message gives the range.
  void check_range(const Table& tb, std::string_view key, double v,
                   const PlausibleRange& range) const {
    if (!range.contains(v))
      fail(line(tb, key), join(tb.path, key),
           fmt::format("{} is outside the plausible range {}", v, range.describe()));
  }

  // A finite number within its plausible range.
  double number_in(const Table& tb, std::string_view key, const PlausibleRange& range) const {
    const double v = number(tb, key);
    check_range(tb, key, v, range);
    return v;
  }

  // A number that must be positive (or not negative), then lie in its plausible range: the
  // semantic check first, as its message says more.
  double positive_in(const Table& tb, std::string_view key, const PlausibleRange& range) const {
    const double v = number(tb, key);
    positive(tb, key, v);
    check_range(tb, key, v, range);
    return v;
  }
  double non_negative_in(const Table& tb, std::string_view key, const PlausibleRange& range) const {
    const double v = number(tb, key);
    non_negative(tb, key, v);
    check_range(tb, key, v, range);
    return v;
  }

  // An array of numbers, each within the plausible range (reported at its element).
  template <std::size_t N>
  std::array<double, N> numbers_in(const Table& tb, std::string_view key,
                                   const std::array<std::string_view, N>& names,
                                   const PlausibleRange& range) const {
    const std::array<double, N> v = numbers<N>(tb, key, names);
    const toml::array& a = *tb.t.get(key)->as_array();
    for (std::size_t i = 0; i < N; ++i)
      if (!range.contains(v[i]))
        fail(line_of(*a.get(i)), fmt::format("{}[{}]", join(tb.path, key), i),
             fmt::format("{} = {} is outside the plausible range {}", names[i], v[i],
                         range.describe()));
    return v;
  }

  // An integer in [least, most].
  int integer_in(const Table& tb, std::string_view key, int least, int most) const {
    const std::int64_t v = integer(tb, key);
    if (v < least || v > most)
      fail(line(tb, key), join(tb.path, key),
           fmt::format("{} is outside the allowed range [{}, {}]", v, least, most));
    return static_cast<int>(v);
  }

  // A number in [lo, hi].
  void within(const Table& tb, std::string_view key, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi))
      fail(line(tb, key), join(tb.path, key), fmt::format("{} is outside [{}, {}]", v, lo, hi));
  }

 private:
  std::string file_;
};

// The whole text of a configuration file; ConfigError (naming the file) when it is not a regular
// file (a directory, a device such as /dev/zero, a pipe), cannot be opened or read, or is larger
// than max_bytes.
inline std::string read_file(const std::filesystem::path& path,
                             std::uintmax_t max_bytes = limits::kMaxConfigBytes) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status))
    throw ConfigError(name, 0, "", "cannot read: is a directory");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw ConfigError(name, 0, "", "cannot read: not a regular file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(name, 0, "",
                      "cannot open: " + (err != 0 ? std::generic_category().message(err)
                                                  : std::string("unknown error")));
  }
  // Read at most one byte past the limit, so a file that grows while it is read cannot hang us.
  std::string text(static_cast<std::size_t>(max_bytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError(name, 0, "", "cannot read the file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes)
    throw ConfigError(
        name, 0, "",
        fmt::format("larger than the limit of {} bytes for this kind of file", max_bytes));
  return text;
}

}  // namespace rmpc::config::toml_reader
