#include "rmpc/config/arm_config.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "rmpc/config/config_error.h"

static_assert(TOML_EXCEPTIONS, "the loader relies on toml::parse throwing toml::parse_error");

namespace rmpc::config {
namespace {

int line_of(const toml::source_region& s) {
  return static_cast<int>(s.begin.line);
}
int line_of(const toml::node& n) {
  return line_of(n.source());
}

std::string type_name(const toml::node& n) {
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

std::string join(std::string_view path, std::string_view key) {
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

 private:
  std::string file_;
};

ArmConfig read(const Reader& r, const toml::table& root) {
  ArmConfig c;
  const Table top{root, ""};
  r.expect_keys(top, {"arm", "workspace", "disturbance", "controller"});

  const Table arm = r.table(top, "arm");
  r.expect_keys(arm, {"name", "link_lengths", "joint_bounds", "rate_bounds"});
  c.name = r.string(arm, "name");
  const auto links = r.numbers<3>(arm, "link_lengths", {"L1", "L2", "L3"});
  r.check_elements(arm, "link_lengths", links, "L", true);
  c.links = model::LinkLengths{links[0], links[1], links[2]};
  c.joint_bounds = r.joint_bounds(r.table(arm, "joint_bounds"));
  c.rate_bounds = r.joint_bounds(r.table(arm, "rate_bounds"));

  const Table ws = r.table(top, "workspace");
  r.expect_keys(ws, {"reach_radius", "floor", "ceiling"});
  c.r_arm = r.number(ws, "reach_radius");
  r.positive(ws, "reach_radius", c.r_arm);
  c.z_min = r.number(ws, "floor");
  c.z_max = r.number(ws, "ceiling");
  if (c.z_min > c.z_max)
    r.fail(Reader::line(ws, "floor"), join(ws.path, "floor"),
           fmt::format("floor {} is above ceiling {}", c.z_min, c.z_max));

  const Table dist = r.table(top, "disturbance");
  r.expect_keys(dist, {"delta_v", "delta_z"});
  c.delta_v = r.number(dist, "delta_v");
  r.non_negative(dist, "delta_v", c.delta_v);
  c.delta_z = r.number(dist, "delta_z");
  r.non_negative(dist, "delta_z", c.delta_z);

  const Table ctl = r.table(top, "controller");
  r.expect_keys(ctl, {"sample_time", "horizon", "weights", "slack_max", "progress_weight"});
  c.dt = r.number(ctl, "sample_time");
  r.positive(ctl, "sample_time", c.dt);
  const std::int64_t n = r.integer(ctl, "horizon");
  if (n < 1)
    r.fail(Reader::line(ctl, "horizon"), join(ctl.path, "horizon"),
           fmt::format("{} is below 1", n));
  if (n > std::numeric_limits<int>::max())
    r.fail(Reader::line(ctl, "horizon"), join(ctl.path, "horizon"),
           fmt::format("{} is too large", n));
  c.horizon = static_cast<int>(n);
  c.weights = r.numbers<4>(ctl, "weights", {"c1", "c2", "c3", "c4"});
  r.check_elements(ctl, "weights", c.weights, "c", false);
  c.eps_max = r.number(ctl, "slack_max");
  r.non_negative(ctl, "slack_max", c.eps_max);
  c.w_theta = r.number(ctl, "progress_weight");
  r.non_negative(ctl, "progress_weight", c.w_theta);

  // Cross checks, once every value is known to be valid on its own.
  if (!(c.reach_tightened() > 0.0))
    r.fail(Reader::line(dist, "delta_v"), join(dist.path, "delta_v"),
           fmt::format("the tightened reach radius R_arm - delta_v * dt = {} - {} * {} = {} is not "
                       "positive",
                       c.r_arm, c.delta_v, c.dt, c.reach_tightened()));
  return c;
}

}  // namespace

ArmConfig parse_arm_config(std::string_view toml_text, std::string_view source_name) {
  const Reader r{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    r.fail(line_of(e.source()), "", fmt::format("TOML syntax error: {}", e.description()));
  }
  return read(r, root);
}

ArmConfig load_arm_config(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(name, 0, "", "cannot read: is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(name, 0, "",
                      "cannot open: " + (err != 0 ? std::generic_category().message(err)
                                                  : std::string("unknown error")));
  }
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw ConfigError(name, 0, "", "cannot read the file");
  return parse_arm_config(text, name);
}

}  // namespace rmpc::config
