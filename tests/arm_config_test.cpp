#include "rmpc/config/arm_config.h"

#include <catch2/catch.hpp>

#include "extreme_numbers.h"
#include "replace_line.h"

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>

#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/config/config_error.h"
#include "scratch_dir.h"

using rmpc::config::ArmConfig;
using rmpc::config::ConfigError;
using rmpc::config::load_arm_config;
using rmpc::config::parse_arm_config;

namespace {

const std::filesystem::path kDefaultArm =
    std::filesystem::path(RMPC_SOURCE_DIR) / "examples" / "arms" / "default-arm.toml";

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A valid file, the default arm, with line numbers known to the tests below (TOML lets
// [arm.acceleration_bounds] come last, after [controller]):
constexpr std::string_view kValid = R"([arm]
name = "test-arm"
link_lengths = [2.5, 2.0, 1.0]

[arm.joint_bounds]
alpha = [-1.0, 0.5]
beta = [-1.2, 1.4]
gamma = [0.0, 3.1]
theta = [-3.141592653589793, 3.141592653589793]

[arm.rate_bounds]
alpha = [-0.8, 0.8]
beta = [-0.8, 0.8]
gamma = [-0.8, 0.8]
theta = [-1.0, 1.0]

[workspace]
reach_radius = 5.0
floor = 0.2
ceiling = 6.0

[disturbance]
delta_v = 0.3
delta_z = 0.1

[controller]
sample_time = 0.1
horizon = 20
weights = [1.0, 3.0, 5.0, 100.0]
slack_max = 3.0
progress_weight = 10.0

[arm.acceleration_bounds]
alpha = 2.0
beta = 2.0
gamma = 2.0
theta = 2.0
)";

// kValid with line `line` (1-based) replaced by `text` (which may hold several lines, or none).
std::string with_line(int line, std::string_view text) {
  return rmpc::testing::replace_line(kValid, line, text);
}

// kValid without the table [disturbance] (lines 22-25).
std::string without_disturbance() {
  std::string text(kValid);
  const auto from = text.find("[disturbance]");
  text.erase(from, text.find("[controller]") - from);
  return text;
}

struct Expected {
  int line;
  std::string key;
  std::string message_part;
};

// Parses `text` as "bad.toml" and checks the ConfigError names the file, the line and the key,
// both in its accessors and in what().
void check_error(const std::string& text, const Expected& e) {
  INFO(text);
  try {
    (void)parse_arm_config(text, "bad.toml");
    FAIL("no ConfigError");
  } catch (const ConfigError& err) {
    const std::string what = err.what();
    INFO(what);
    CHECK(err.file() == "bad.toml");
    CHECK(err.line() == e.line);
    CHECK(err.key() == e.key);
    const std::string location = "bad.toml:" + std::to_string(e.line) + ": ";
    CHECK(what.rfind(location, 0) == 0);
    if (!e.key.empty()) CHECK(what.rfind(location + e.key + ": ", 0) == 0);
    CHECK(what.find(e.message_part) != std::string::npos);
  }
}

void check_default_arm(const ArmConfig& c) {
  CHECK(c.links.l1 == 2.5);
  CHECK(c.links.l2 == 2.0);
  CHECK(c.links.l3 == 1.0);

  CHECK(c.joint_bounds.alpha.lower == -1.0);
  CHECK(c.joint_bounds.alpha.upper == 0.5);
  CHECK(c.joint_bounds.beta.lower == -1.2);
  CHECK(c.joint_bounds.beta.upper == 1.4);
  CHECK(c.joint_bounds.gamma.lower == 0.0);
  CHECK(c.joint_bounds.gamma.upper == 3.1);
  CHECK(c.joint_bounds.theta.lower == -std::numbers::pi);
  CHECK(c.joint_bounds.theta.upper == std::numbers::pi);

  CHECK(c.rate_bounds.alpha.lower == -0.8);
  CHECK(c.rate_bounds.alpha.upper == 0.8);
  CHECK(c.rate_bounds.beta.lower == -0.8);
  CHECK(c.rate_bounds.beta.upper == 0.8);
  CHECK(c.rate_bounds.gamma.lower == -0.8);
  CHECK(c.rate_bounds.gamma.upper == 0.8);
  CHECK(c.rate_bounds.theta.lower == -1.0);
  CHECK(c.rate_bounds.theta.upper == 1.0);

  for (double a : c.acceleration_bounds) CHECK(a == 2.0);

  CHECK(c.r_arm == 5.0);
  CHECK(c.z_min == 0.2);
  CHECK(c.z_max == 6.0);
  CHECK(c.delta_v == 0.3);
  CHECK(c.delta_z == 0.1);
  CHECK(c.dt == 0.1);
  CHECK(c.horizon == 20);
  CHECK(c.weights[0] == 1.0);
  CHECK(c.weights[1] == 3.0);
  CHECK(c.weights[2] == 5.0);
  CHECK(c.weights[3] == 100.0);
  CHECK(c.slack_max == 3.0);
  CHECK(c.progress_weight == 10.0);

  CHECK(c.delta_r() == Approx(0.03).margin(1e-15));
  CHECK(c.reach_tightened() == Approx(4.97).margin(1e-15));  // the spec's R_eff
}

}  // namespace

TEST_CASE("examples/arms/default-arm.toml is the default arm of the reference problem") {
  const ArmConfig c = load_arm_config(kDefaultArm);
  CHECK(c.name == "default-arm");
  check_default_arm(c);

  const auto lo = c.joint_bounds.lower();
  const auto hi = c.rate_bounds.upper();
  CHECK(lo[0] == -1.0);
  CHECK(lo[3] == -std::numbers::pi);
  CHECK(hi[1] == 0.8);
  CHECK(hi[3] == 1.0);
}

TEST_CASE("the inline test file is the default arm too") {
  const ArmConfig c = parse_arm_config(kValid, "valid.toml");
  CHECK(c.name == "test-arm");
  check_default_arm(c);
}

TEST_CASE("integers are accepted where numbers are expected") {
  const ArmConfig c = parse_arm_config(with_line(12, "alpha = [-1, 1]"), "ints.toml");
  CHECK(c.rate_bounds.alpha.lower == -1.0);
  CHECK(c.rate_bounds.alpha.upper == 1.0);
  CHECK(parse_arm_config(with_line(20, "ceiling = 6"), "ints.toml").z_max == 6.0);
  CHECK(parse_arm_config(with_line(31, "progress_weight = 10"), "ints.toml").progress_weight ==
        10.0);
  CHECK(parse_arm_config(with_line(34, "alpha = 3"), "ints.toml").acceleration_bounds[0] == 3.0);
}

TEST_CASE("equal bounds and zero disturbances are valid") {
  CHECK(parse_arm_config(with_line(6, "alpha = [0.25, 0.25]"), "t.toml").joint_bounds.alpha.upper ==
        0.25);
  CHECK(parse_arm_config(with_line(23, "delta_v = 0"), "t.toml").reach_tightened() == 5.0);
  CHECK(parse_arm_config(with_line(24, "delta_z = 0.0"), "t.toml").delta_z == 0.0);
}

TEST_CASE("other TOML spellings of the same file are accepted") {
  const std::string inline_tables =
      R"(arm = { name = "a", link_lengths = [2.5, 2.0, 1.0], joint_bounds = { alpha = [-1.0, 0.5], beta = [-1.2, 1.4], gamma = [0.0, 3.1], theta = [-3.141592653589793, 3.141592653589793] }, rate_bounds = { alpha = [-0.8, 0.8], beta = [-0.8, 0.8], gamma = [-0.8, 0.8], theta = [-1.0, 1.0] }, acceleration_bounds = { alpha = 2.0, beta = 2.0, gamma = 2.0, theta = 2.0 } }
workspace.reach_radius = 5.0
workspace.floor = 0.2
workspace.ceiling = 6.0
disturbance = { delta_v = 0.3, delta_z = 0.1 }
[controller]
sample_time = 0.1
horizon = 20
weights = [
  1.0,
  3.0,
  5.0,
  100.0,
]
slack_max = 3.0
progress_weight = 10.0
)";
  check_default_arm(parse_arm_config(inline_tables, "inline.toml"));
}

TEST_CASE("TOML syntax errors carry toml++'s line") {
  check_error(with_line(19, "floor = "), {19, "", "TOML syntax error"});
  check_error(with_line(7, "beta = [-1.2, 1.4"), {8, "", "TOML syntax error"});
  check_error(with_line(24, "delta_z = 0.1\ndelta_z = 0.2"), {25, "", "TOML syntax error"});
}

TEST_CASE("a missing key is reported at the line of its table") {
  check_error(with_line(2, ""), {1, "arm.name", "missing key"});
  check_error(with_line(9, ""), {5, "arm.joint_bounds.theta", "missing key"});
  check_error(with_line(14, ""), {11, "arm.rate_bounds.gamma", "missing key"});
  check_error(with_line(20, ""), {17, "workspace.ceiling", "missing key"});
  check_error(with_line(28, ""), {26, "controller.horizon", "missing key"});
  // A whole table, at the line of the root table: 1.
  check_error(without_disturbance(), {1, "disturbance", "missing table"});
}

TEST_CASE("an unknown key is named, at its own line") {
  check_error(with_line(6, "alfa = [-1.0, 0.5]"),
              {6, "arm.joint_bounds.alfa", "unknown key (expected one of: alpha, beta"});
  check_error(with_line(31, "progress_weight = 10.0\nprogres_weight = 10.0"),
              {32, "controller.progres_weight", "unknown key"});
  check_error(with_line(2, "name = \"a\"\ncolour = \"red\""), {3, "arm.colour", "unknown key"});
  check_error("title = \"x\"\n" + std::string(kValid), {1, "title", "unknown key"});
  // A misspelt table header: its keys land in an unknown table.
  check_error(with_line(22, "[disturbances]"), {22, "disturbances", "unknown key"});
}

TEST_CASE("a value of the wrong type is named") {
  check_error(with_line(18, "reach_radius = \"5.0\""),
              {18, "workspace.reach_radius", "expected a number, got a string"});
  check_error(with_line(2, "name = 3"), {2, "arm.name", "expected a string, got an integer"});
  check_error(with_line(2, "name = \"\""), {2, "arm.name", "must not be empty"});
  check_error(
      with_line(3, "link_lengths = [2.5, 2.0]"),
      {3, "arm.link_lengths", "expected an array of 3 numbers [L1, L2, L3], got 2 elements"});
  check_error(with_line(3, "link_lengths = 2.5"),
              {3, "arm.link_lengths", "got a floating-point number"});
  check_error(with_line(3, "link_lengths = [2.5, \"2.0\", 1.0]"),
              {3, "arm.link_lengths[1]", "expected a number, got a string"});
  check_error(with_line(7, "beta = [-1.2, 1.4, 2.0]"),
              {7, "arm.joint_bounds.beta", "an array of 2 numbers [lower, upper], got 3 elements"});
  check_error(with_line(15, "theta = 1.0"), {15, "arm.rate_bounds.theta", "got a floating-point"});
  check_error(with_line(29, "weights = [1.0, 3.0, 5.0]"),
              {29, "controller.weights", "4 numbers [c1, c2, c3, c4], got 3 elements"});
  check_error(with_line(29, "weights = [1.0, 3.0, 5.0, true]"),
              {29, "controller.weights[3]", "expected a number, got a boolean"});
  check_error("disturbance = 0.3\n" + without_disturbance(),
              {1, "disturbance", "expected a table, got a floating-point number"});
  check_error(with_line(24, "delta_z = 1979-05-27"), {24, "disturbance.delta_z", "got a date"});
  // In a multi-line array the element's own line is named.
  check_error(with_line(29, "weights = [\n  1.0,\n  3.0,\n  \"5.0\",\n  100.0,\n]"),
              {32, "controller.weights[2]", "expected a number, got a string"});
}

TEST_CASE("lengths, the reach radius and the sample time must be positive") {
  check_error(with_line(3, "link_lengths = [-2.5, 2.0, 1.0]"),
              {3, "arm.link_lengths[0]", "L1 = -2.5 is not positive"});
  check_error(with_line(3, "link_lengths = [2.5, 2.0, 0]"),
              {3, "arm.link_lengths[2]", "L3 = 0 is not positive"});
  check_error(with_line(18, "reach_radius = 0.0"),
              {18, "workspace.reach_radius", "0 is not positive"});
  check_error(with_line(27, "sample_time = -0.1"),
              {27, "controller.sample_time", "-0.1 is not positive"});
}

TEST_CASE("disturbance bounds, weights and the slack bound must not be negative") {
  check_error(with_line(23, "delta_v = -0.3"), {23, "disturbance.delta_v", "-0.3 is negative"});
  check_error(with_line(24, "delta_z = -0.1"), {24, "disturbance.delta_z", "-0.1 is negative"});
  check_error(with_line(29, "weights = [1.0, -3.0, 5.0, 100.0]"),
              {29, "controller.weights[1]", "c2 = -3 is negative"});
  check_error(with_line(30, "slack_max = -1"), {30, "controller.slack_max", "-1 is negative"});
  check_error(with_line(31, "progress_weight = -10.0"),
              {31, "controller.progress_weight", "-10 is negative"});
  // The tightened reach R_arm - delta_v dt must stay positive.
  check_error(rmpc::testing::replace_line(with_line(23, "delta_v = 5"), 27, "sample_time = 1"),
              {23, "disturbance.delta_v", "tightened reach radius"});
}

TEST_CASE("a lower bound above its upper bound") {
  check_error(with_line(6, "alpha = [0.6, 0.5]"),
              {6, "arm.joint_bounds.alpha", "lower bound 0.6 is above upper bound 0.5"});
  check_error(with_line(15, "theta = [1.0, -1.0]"),
              {15, "arm.rate_bounds.theta", "lower bound 1 is above upper bound -1"});
  check_error(with_line(19, "floor = 6.5"),
              {19, "workspace.floor", "floor 6.5 is not below ceiling 6"});
}

TEST_CASE("the horizon is an integer of at least 1") {
  check_error(with_line(28, "horizon = 0"),
              {28, "controller.horizon", "0 is outside the allowed range [1, 1000]"});
  check_error(with_line(28, "horizon = -3"),
              {28, "controller.horizon", "-3 is outside the allowed range [1, 1000]"});
  check_error(
      with_line(28, "horizon = 20.5"),
      {28, "controller.horizon", "expected an integer, got the floating-point number 20.5"});
  check_error(with_line(28, "horizon = 20.0"), {28, "controller.horizon", "expected an integer"});
  check_error(with_line(28, "horizon = \"20\""),
              {28, "controller.horizon", "expected an integer, got a string"});
  check_error(with_line(28, "horizon = 9999999999"),
              {28, "controller.horizon", "9999999999 is outside the allowed range [1, 1000]"});
  // A horizon the code generator and the solver could not size is refused here, located.
  check_error(with_line(28, "horizon = 100000"), {28, "controller.horizon", "[1, 1000]"});
  CHECK(parse_arm_config(with_line(28, "horizon = 1000"), "t.toml").horizon == 1000);
}

TEST_CASE("every number has a plausible range, given in the message") {
  const std::string outside = "is outside the plausible range ";
  check_error(with_line(3, "link_lengths = [1e300, 2.0, 1.0]"),
              {3, "arm.link_lengths[0]", "L1 = 1e+300 " + outside + "(0, 100] m"});
  check_error(with_line(3, "link_lengths = [2.5, 2.0, 101]"),
              {3, "arm.link_lengths[2]", "L3 = 101 " + outside + "(0, 100] m"});
  check_error(with_line(6, "alpha = [-1.0, 1e300]"),
              {6, "arm.joint_bounds.alpha[1]", "upper = 1e+300 " + outside + "[-12.56"});
  check_error(with_line(9, "theta = [-13.0, 3.0]"),
              {9, "arm.joint_bounds.theta[0]", "lower = -13 " + outside});
  check_error(with_line(15, "theta = [-1e300, 1.0]"),
              {15, "arm.rate_bounds.theta[0]", outside + "[-100, 100] rad/s"});
  check_error(with_line(18, "reach_radius = 1e300"),
              {18, "workspace.reach_radius", "1e+300 " + outside + "(0, 100] m"});
  check_error(with_line(19, "floor = -1e300"),
              {19, "workspace.floor", outside + "[-1000, 1000] m"});
  check_error(with_line(20, "ceiling = 1e300"),
              {20, "workspace.ceiling", outside + "[-1000, 1000] m"});
  check_error(with_line(23, "delta_v = 1e300"),
              {23, "disturbance.delta_v", outside + "[0, 20] m/s"});
  check_error(with_line(24, "delta_z = 1e300"),
              {24, "disturbance.delta_z", outside + "[0, 100] m"});
  check_error(with_line(27, "sample_time = 5e-324"),
              {27, "controller.sample_time", outside + "[0.001, 1] s"});
  check_error(with_line(27, "sample_time = 1e-9"),
              {27, "controller.sample_time", outside + "[0.001, 1] s"});
  check_error(with_line(27, "sample_time = 2"),
              {27, "controller.sample_time", "2 " + outside + "[0.001, 1] s"});
  check_error(with_line(29, "weights = [1.0, 3.0, 1e300, 100.0]"),
              {29, "controller.weights[2]", "c3 = 1e+300 " + outside + "[0, 1000000]"});
  check_error(with_line(30, "slack_max = 1e300"),
              {30, "controller.slack_max", outside + "[0, 1000000]"});
  check_error(with_line(31, "progress_weight = 1e300"),
              {31, "controller.progress_weight", outside + "[0, 1000000]"});
  // The ends of the ranges are valid.
  CHECK(parse_arm_config(with_line(27, "sample_time = 0.001"), "t.toml").dt == 0.001);
  CHECK(parse_arm_config(with_line(27, "sample_time = 1"), "t.toml").dt == 1.0);
  CHECK(parse_arm_config(with_line(20, "ceiling = 1000"), "t.toml").z_max == 1000.0);
}

TEST_CASE("every rate bound contains 0: the arm must be able to stand still") {
  check_error(with_line(12, "alpha = [0.1, 0.8]"),
              {12, "arm.rate_bounds.alpha", "[0.1, 0.8] does not contain 0"});
  check_error(with_line(15, "theta = [-1.0, -0.5]"),
              {15, "arm.rate_bounds.theta", "does not contain 0: the arm could not stand still"});
  // A joint that may move one way only, or not at all, can still stand still.
  CHECK(parse_arm_config(with_line(13, "beta = [0.0, 0.8]"), "t.toml").rate_bounds.beta.lower ==
        0.0);
  CHECK(parse_arm_config(with_line(14, "gamma = [0, 0]"), "t.toml").rate_bounds.gamma.upper == 0.0);
}

TEST_CASE("the floor is below the ceiling") {
  check_error(with_line(19, "floor = 6.0"),
              {19, "workspace.floor", "floor 6 is not below ceiling 6"});
}

TEST_CASE("the arm's name is an identifier the code generator can use as a C prefix") {
  for (const char* good : {"a", "default-arm", "Arm_2", "_arm", "kuka-kr10-r1100"})
    CHECK(parse_arm_config(with_line(2, "name = \"" + std::string(good) + "\""), "t.toml").name ==
          good);
  check_error(with_line(2, "name = \"default arm\""),
              {2, "arm.name", "'default arm' is not a name of letters, digits, '_' and '-'"});
  check_error(with_line(2, "name = \"arm.v2\""), {2, "arm.name", "starting with a letter or '_'"});
  check_error(with_line(2, "name = \"2arm\""), {2, "arm.name", "starting with a letter or '_'"});
  check_error(with_line(2, "name = \"-arm\""), {2, "arm.name", "starting with a letter or '_'"});
  check_error(with_line(2, "name = \"bras-\u00e9\""), {2, "arm.name", "letters, digits"});
  check_error(with_line(2, "name = \"__arm\""), {2, "arm.name", "C reserves"});
  check_error(with_line(2, "name = \"_Arm\""), {2, "arm.name", "C reserves"});
  check_error(with_line(2, "name = \"" + std::string(65, 'a') + "\""),
              {2, "arm.name", "65 characters, more than 64"});
  CHECK(parse_arm_config(with_line(2, "name = \"" + std::string(64, 'a') + "\""), "t.toml")
            .name.size() == 64);
}

TEST_CASE("a string with an embedded NUL is refused, not cut") {
  check_error(with_line(2, "name = \"arm\\u0000x\""), {2, "arm.name", "NUL"});
}

TEST_CASE("non-finite numbers are rejected") {
  check_error(with_line(20, "ceiling = inf"), {20, "workspace.ceiling", "inf is not a finite"});
  check_error(with_line(24, "delta_z = nan"), {24, "disturbance.delta_z", "nan is not a finite"});
  check_error(with_line(8, "gamma = [0.0, +inf]"),
              {8, "arm.joint_bounds.gamma[1]", "inf is not a finite"});
  check_error(with_line(30, "slack_max = -inf"),
              {30, "controller.slack_max", "-inf is not a finite"});
}

TEST_CASE("a file that cannot be read") {
  const auto missing = std::filesystem::path(RMPC_SOURCE_DIR) / "examples" / "arms" / "none.toml";
  try {
    (void)load_arm_config(missing);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.file() == missing.string());
    CHECK(e.line() == 0);
    CHECK(e.key().empty());
    CHECK(std::string(e.what()) == missing.string() + ": cannot open: No such file or directory");
  }
  try {
    (void)load_arm_config(kDefaultArm.parent_path());
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.file() == kDefaultArm.parent_path().string());
    CHECK(std::string(e.what()).find("is a directory") != std::string::npos);
  }
}

TEST_CASE("errors from a file name that file") {
  const auto dir = rmpc_test::scratch_dir("arm_config_test");
  const auto path = dir / "typo.toml";
  {
    std::ofstream out(path);
    out << with_line(18, "rach_radius = 5.0");
  }
  try {
    (void)load_arm_config(path);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).rfind(path.string() + ":18: workspace.rach_radius: unknown key",
                                      0) == 0);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("removing any one line or truncating the file never crashes") {
  const std::string text = read_text(kDefaultArm);
  std::istringstream in(text);
  std::string l;
  int n = 0;
  for (int i = 1; std::getline(in, l); ++i) {
    const auto first = l.find_first_not_of(' ');
    if (first == std::string::npos || l[first] == '#') continue;
    ++n;
    // Every key is required, and dropping a table header moves its keys into another table.
    INFO("without line " << i << ": " << l);
    std::string dropped;
    std::istringstream again(text);
    std::string m;
    for (int j = 1; std::getline(again, m); ++j)
      if (j != i) dropped += m + "\n";
    CHECK_THROWS_AS(parse_arm_config(dropped, "dropped.toml"), ConfigError);
  }
  CHECK(n == 31);
  for (std::size_t size = 0; size < text.size(); ++size) {
    INFO("truncated to " << size << " bytes");
    try {
      (void)parse_arm_config(std::string_view(text).substr(0, size), "truncated.toml");
    } catch (const ConfigError&) {
    }
  }
}

TEST_CASE("any number replaced by an extreme value is read or refused with a ConfigError") {
  // Every other outcome (std::bad_alloc, std::invalid_argument from deeper down, a hang) is a
  // value whose range or cross-check is missing.
  const int tried = rmpc::testing::for_each_extreme_number(
      std::string(kValid), [](const std::string& text, int line, const std::string& mutated) {
        INFO("line " << line << ": " << mutated);
        try {
          (void)parse_arm_config(text, "m.toml");
        } catch (const ConfigError&) {
        }
      });
  CHECK(tried > 300);
}

TEST_CASE("the acceleration bounds are required, one positive number per joint, each named") {
  CHECK(parse_arm_config(with_line(35, "beta = 0.5"), "t.toml").acceleration_bounds[1] == 0.5);
  check_error(with_line(36, ""), {33, "arm.acceleration_bounds.gamma", "missing key"});
  std::string without(kValid);
  without.erase(without.find("\n[arm.acceleration_bounds]"));
  check_error(without + "\n", {1, "arm.acceleration_bounds", "missing table"});
  check_error(with_line(34, "alfa = 2.0"),
              {34, "arm.acceleration_bounds.alfa", "unknown key (expected one of: alpha, beta"});
  check_error(with_line(35, "beta = [2.0, 2.0]"),
              {35, "arm.acceleration_bounds.beta", "expected a number, got an array"});
  check_error(with_line(37, "theta = \"2\""),
              {37, "arm.acceleration_bounds.theta", "expected a number, got a string"});
  const std::string outside = "is outside the plausible range [0.01, 10000] rad/s^2";
  check_error(with_line(34, "alpha = 0"), {34, "arm.acceleration_bounds.alpha", outside});
  check_error(with_line(36, "gamma = -2.0"), {36, "arm.acceleration_bounds.gamma", outside});
  check_error(with_line(37, "theta = 1e300"), {37, "arm.acceleration_bounds.theta", outside});
  check_error(with_line(37, "theta = nan"),
              {37, "arm.acceleration_bounds.theta", "nan is not a finite number"});
  CHECK(parse_arm_config(with_line(37, "theta = 10000"), "t.toml").acceleration_bounds[3] == 1e4);
  // Files made for one arm are checked against its fingerprint, which the bounds enter.
  CHECK(rmpc::config::arm_fingerprint(parse_arm_config(with_line(35, "beta = 0.5"), "t.toml")) !=
        rmpc::config::arm_fingerprint(parse_arm_config(kValid, "t.toml")));
}
