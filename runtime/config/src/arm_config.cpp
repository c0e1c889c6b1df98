#include "rmpc/config/arm_config.h"

#include <algorithm>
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
#include "rmpc/config/plausible_range.h"
#include "rmpc/config/toml_reader.h"

namespace rmpc::config {
namespace {

using toml_reader::join;
using toml_reader::line_of;
using toml_reader::Reader;
using toml_reader::Table;

constexpr std::array<std::string_view, 4> kJoints = {"alpha", "beta", "gamma", "theta"};

// The name becomes the C prefix of the arm's solver package (nlp::package_name turns '-' into
// '_'), so it must be one the code generator accepts: ASCII letters, digits, '_' and '-',
// starting with a letter or '_', not beginning as the identifiers C reserves to the
// implementation (__x, _X).
void check_name(const Reader& r, const Table& arm, const std::string& name) {
  const auto fail = [&](const std::string& why) {
    r.fail(Reader::line(arm, "name"), join(arm.path, "name"), why);
  };
  if (name.size() > limits::kMaxNameLength)
    fail(fmt::format("{} characters, more than {}", name.size(), limits::kMaxNameLength));
  const auto letter = [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_';
  };
  const auto other = [&](char ch) { return letter(ch) || (ch >= '0' && ch <= '9') || ch == '-'; };
  if (!letter(name[0]) || !std::all_of(name.begin(), name.end(), other))
    fail(
        fmt::format("'{}' is not a name of letters, digits, '_' and '-' starting with a letter "
                    "or '_' (it becomes the C prefix of the arm's solver package)",
                    name));
  if (name.size() >= 2 && name[0] == '_' && (name[1] == '_' || (name[1] >= 'A' && name[1] <= 'Z')))
    fail(
        fmt::format("'{}' begins with '__' or '_' and a capital letter, which C reserves to the "
                    "implementation (it becomes the C prefix of the arm's solver package)",
                    name));
}

// Joint or rate bounds: lower <= upper, both ends within `range`.
JointBounds bounds_in(const Reader& r, const Table& tb, const PlausibleRange& range) {
  const JointBounds b = r.joint_bounds(tb);
  for (std::string_view key : kJoints) (void)r.numbers_in<2>(tb, key, {"lower", "upper"}, range);
  return b;
}

void read_arm(const Reader& r, const Table& top, ArmConfig& c) {
  const Table arm = r.table(top, "arm");
  r.expect_keys(arm,
                {"name", "link_lengths", "joint_bounds", "rate_bounds", "acceleration_bounds"});
  c.name = r.string(arm, "name");
  check_name(r, arm, c.name);
  const auto links = r.numbers<3>(arm, "link_lengths", {"L1", "L2", "L3"});
  r.check_elements(arm, "link_lengths", links, "L", true);
  (void)r.numbers_in<3>(arm, "link_lengths", {"L1", "L2", "L3"}, limits::kLength);
  c.links = model::LinkLengths{links[0], links[1], links[2]};
  c.joint_bounds = bounds_in(r, r.table(arm, "joint_bounds"), limits::kAngle);
  const Table rates = r.table(arm, "rate_bounds");
  c.rate_bounds = bounds_in(r, rates, limits::kRate);
  // The arm must be able to stand still: the protective stop and the dwells command u = 0.
  const auto rate = c.rate_bounds.as_array();
  for (std::size_t i = 0; i < kJoints.size(); ++i)
    if (!rate[i].contains(0.0))
      r.fail(Reader::line(rates, kJoints[i]), join(rates.path, kJoints[i]),
             fmt::format("[{}, {}] does not contain 0: the arm could not stand still",
                         rate[i].lower, rate[i].upper));
  const Table accel = r.table(arm, "acceleration_bounds");
  r.expect_keys(accel, {"alpha", "beta", "gamma", "theta"});
  for (std::size_t i = 0; i < kJoints.size(); ++i)
    c.acceleration_bounds[i] = r.number_in(accel, kJoints[i], limits::kAcceleration);
}

void read_workspace(const Reader& r, const Table& top, ArmConfig& c) {
  const Table ws = r.table(top, "workspace");
  r.expect_keys(ws, {"reach_radius", "floor", "ceiling"});
  c.r_arm = r.positive_in(ws, "reach_radius", limits::kLength);
  c.z_min = r.number_in(ws, "floor", limits::kCoordinate);
  c.z_max = r.number_in(ws, "ceiling", limits::kCoordinate);
  if (!(c.z_min < c.z_max))
    r.fail(Reader::line(ws, "floor"), join(ws.path, "floor"),
           fmt::format("floor {} is not below ceiling {}", c.z_min, c.z_max));
}

void read_controller(const Reader& r, const Table& top, ArmConfig& c) {
  const Table ctl = r.table(top, "controller");
  r.expect_keys(ctl, {"sample_time", "horizon", "weights", "slack_max", "progress_weight"});
  c.dt = r.positive_in(ctl, "sample_time", limits::kSampleTime);
  c.horizon = r.integer_in(ctl, "horizon", 1, limits::kMaxHorizon);
  c.weights = r.numbers<4>(ctl, "weights", {"c1", "c2", "c3", "c4"});
  r.check_elements(ctl, "weights", c.weights, "c", false);
  (void)r.numbers_in<4>(ctl, "weights", {"c1", "c2", "c3", "c4"}, limits::kWeight);
  c.slack_max = r.non_negative_in(ctl, "slack_max", limits::kWeight);
  c.progress_weight = r.non_negative_in(ctl, "progress_weight", limits::kWeight);
}

// Every value is checked on its own (the semantic check, then its plausible range), then across.
ArmConfig read(const Reader& r, const toml::table& root) {
  ArmConfig c;
  const Table top{root, ""};
  r.expect_keys(top, {"arm", "workspace", "disturbance", "controller"});
  read_arm(r, top, c);
  read_workspace(r, top, c);

  const Table dist = r.table(top, "disturbance");
  r.expect_keys(dist, {"delta_v", "delta_z"});
  c.delta_v = r.non_negative_in(dist, "delta_v", limits::kSpeed);
  c.delta_z = r.non_negative_in(dist, "delta_z", limits::kNonNegativeLength);

  read_controller(r, top, c);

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
  const toml::table root = r.parse(toml_text);
  return read(r, root);
}

ArmConfig load_arm_config(const std::filesystem::path& path) {
  return parse_arm_config(toml_reader::read_file(path), path.string());
}

}  // namespace rmpc::config
