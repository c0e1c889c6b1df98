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
#include "rmpc/config/toml_reader.h"

namespace rmpc::config {
namespace {

using toml_reader::join;
using toml_reader::line_of;
using toml_reader::Reader;
using toml_reader::Table;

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
  return parse_arm_config(toml_reader::read_file(path), path.string());
}

}  // namespace rmpc::config
