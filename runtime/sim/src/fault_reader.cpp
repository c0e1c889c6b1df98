#include "rmpc/sim/fault_reader.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "rmpc/config/plausible_range.h"

namespace rmpc::sim {
namespace {

using config::toml_reader::join;
using config::toml_reader::line_of;
using config::toml_reader::Reader;
using config::toml_reader::Table;
namespace limits = config::limits;

constexpr int kMaxFaultTimes = 10000;  // listed dropout times
constexpr int kMaxSamples = static_cast<int>(limits::kMaxSamplesPerRun);

bool has(const Table& tb, std::string_view key) {
  return tb.t.get(key) != nullptr;
}

std::vector<double> times_in(const Reader& r, const Table& tb, std::string_view key) {
  const toml::node& n = r.require(tb, key, "key");
  const std::string path = join(tb.path, key);
  if (!n.is_array()) r.fail(line_of(n), path, "expected an array of times (s)");
  const toml::array& a = *n.as_array();
  if (a.size() > static_cast<std::size_t>(kMaxFaultTimes))
    r.fail(line_of(n), path,
           fmt::format("{} times, more than the limit of {}", a.size(), kMaxFaultTimes));
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string element = fmt::format("{}[{}]", path, i);
    const double v = r.number(a[i], element);
    if (!limits::kDuration.contains(v))
      r.fail(line_of(a[i]), element,
             fmt::format("{} is outside the plausible range {}", v, limits::kDuration.describe()));
    out.push_back(v);
  }
  return out;
}

void read_dropout(const Reader& r, const Table& tb, DropoutFault& d) {
  r.expect_keys(tb, {"rate", "samples", "object", "times"});
  d.rate = r.number_in(tb, "rate", limits::kFraction);
  d.samples = r.integer_in(tb, "samples", 1, kMaxSamples);
  d.object = r.integer_in(tb, "object", -1, limits::kMaxObjects - 1);
  d.times = times_in(r, tb, "times");
}

void read_plant(const Reader& r, const Table& tb, PlantFault& p) {
  const std::string name = r.string(tb, "actuator");
  if (name == "zoh") {
    r.expect_keys(tb, {"actuator", "joint_noise"});
    p.actuator = model::ActuatorModel::kZeroOrderHold;
  } else if (name == "lag") {
    r.expect_keys(tb, {"actuator", "tau", "joint_noise"});
    p.actuator = model::ActuatorModel::kFirstOrderLag;
    p.parameters.tau = r.number_in(tb, "tau", limits::kActuatorTimeConstant);
  } else if (name == "second-order") {
    r.expect_keys(tb, {"actuator", "omega", "zeta", "accel_max", "joint_noise"});
    p.actuator = model::ActuatorModel::kSecondOrder;
    p.parameters.omega = r.number_in(tb, "omega", limits::kNaturalFrequency);
    p.parameters.zeta = r.number_in(tb, "zeta", limits::kDampingRatio);
    p.parameters.accel_max = r.number_in(tb, "accel_max", limits::kAcceleration);
  } else {
    r.fail(Reader::line(tb, "actuator"), join(tb.path, "actuator"),
           fmt::format("'{}' is not an actuator model (zoh, lag or second-order)", name));
  }
  p.joint_noise = r.number_in(tb, "joint_noise", limits::kJointNoise);
}

void read_faults(const Reader& r, const Table& tb, FaultSettings& f) {
  r.expect_keys(tb, {"error_factor", "position_noise", "speed_factor", "missed", "invalid",
                     "dropout", "frozen", "outlier", "late", "solver", "plant"});
  f.any = true;
  if (has(tb, "error_factor"))
    f.error_factor = r.number_in(tb, "error_factor", limits::kErrorFactor);
  if (has(tb, "speed_factor"))
    f.speed_factor = r.number_in(tb, "speed_factor", limits::kSpeedFactor);
  if (has(tb, "position_noise"))
    f.position_noise = r.number_in(tb, "position_noise", limits::kNonNegativeLength);
  const auto rate_table = [&](std::string_view key, double& rate) {
    const Table t = r.table(tb, key);
    r.expect_keys(t, {"rate"});
    rate = r.number_in(t, "rate", limits::kFraction);
  };
  if (has(tb, "missed")) rate_table("missed", f.missed_rate);
  if (has(tb, "invalid")) rate_table("invalid", f.invalid_rate);
  if (has(tb, "dropout")) read_dropout(r, r.table(tb, "dropout"), f.dropout);
  if (has(tb, "frozen")) {
    const Table t = r.table(tb, "frozen");
    r.expect_keys(t, {"rate", "samples"});
    f.frozen.rate = r.number_in(t, "rate", limits::kFraction);
    f.frozen.samples = r.integer_in(t, "samples", 1, kMaxSamples);
  }
  if (has(tb, "outlier")) {
    const Table t = r.table(tb, "outlier");
    r.expect_keys(t, {"rate", "distance"});
    f.outlier.rate = r.number_in(t, "rate", limits::kFraction);
    f.outlier.distance = r.positive_in(t, "distance", limits::kLength);
  }
  if (has(tb, "late")) {
    const Table t = r.table(tb, "late");
    r.expect_keys(t, {"rate", "extra"});
    f.late.rate = r.number_in(t, "rate", limits::kFraction);
    f.late.extra = r.positive_in(t, "extra", limits::kDuration);
  }
  if (has(tb, "solver")) {
    const Table t = r.table(tb, "solver");
    r.expect_keys(t, {"fail_every", "slow_every"});
    f.solver.fail_every = r.integer_in(t, "fail_every", 0, kMaxSamples);
    f.solver.slow_every = r.integer_in(t, "slow_every", 0, kMaxSamples);
  }
  if (has(tb, "plant")) read_plant(r, r.table(tb, "plant"), f.plant);
}

void read_guard(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "guard");
  r.expect_keys(tb, {"max_speed", "max_age", "predict_limit", "position_tolerance"});
  control::GuardSettings g;
  g.max_speed = r.positive_in(tb, "max_speed", limits::kSpeed);
  g.max_age = r.positive_in(tb, "max_age", limits::kDuration);
  g.predict_limit = r.positive_in(tb, "predict_limit", limits::kDuration);
  g.position_tolerance = r.number_in(tb, "position_tolerance", limits::kNonNegativeLength);
  g.detection_radius = s.detection_radius;
  s.guard = g;
}

void read_solver(const Reader& r, const Table& top, SolveSettings& v) {
  const Table tb = r.table(top, "solver");
  r.expect_keys(tb, {"budget", "iterations", "milliseconds"});
  const std::string budget = r.string(tb, "budget");
  if (budget == "iterations")
    v.budget = control::SolveBudget::kIterations;
  else if (budget == "wall-clock")
    v.budget = control::SolveBudget::kWallClock;
  else
    r.fail(Reader::line(tb, "budget"), join(tb.path, "budget"),
           fmt::format("'{}' is not a solve budget (iterations or wall-clock)", budget));
  v.iterations = r.integer_in(tb, "iterations", 1, limits::kMaxSolveIterations);
  v.milliseconds = r.positive_in(tb, "milliseconds", limits::kSolveBudgetMs);
}

void read_prediction(const Reader& r, const Table& top, Scenario& s) {
  const Table tb = r.table(top, "prediction");
  r.expect_keys(tb, {"objects"});
  const std::string objects = r.string(tb, "objects");
  if (objects == "tracked")
    s.track_objects = true;
  else if (objects == "measured")
    s.track_objects = false;
  else
    r.fail(Reader::line(tb, "objects"), join(tb.path, "objects"),
           fmt::format("'{}' is not an object prediction (tracked or measured)", objects));
}

}  // namespace

void read_optional_tables(const Reader& r, const Table& top, Scenario& s) {
  if (has(top, "faults")) s.faults = read_fault_table(r, r.table(top, "faults"));
  if (has(top, "guard")) read_guard(r, top, s);
  if (has(top, "solver")) read_solver(r, top, s.solve);
  if (has(top, "prediction")) read_prediction(r, top, s);
  if (has(top, "monitor")) s.monitor = read_monitor_table(r, r.table(top, "monitor"));
}

safety::MonitorSettings read_monitor_table(const Reader& r, const Table& tb) {
  r.expect_keys(tb, {"object_speed", "lag", "margin", "position_tolerance"});
  safety::MonitorSettings m;
  m.object_speed = r.positive_in(tb, "object_speed", limits::kSpeed);
  m.lag = r.number_in(tb, "lag", limits::kActuatorLag);
  m.margin = r.number_in(tb, "margin", limits::kNonNegativeLength);
  m.position_tolerance = r.number_in(tb, "position_tolerance", limits::kNonNegativeLength);
  return m;
}

FaultSettings read_fault_table(const Reader& r, const Table& tb) {
  FaultSettings f;
  read_faults(r, tb, f);
  return f;
}

void check_fault_object(const Reader& r, const Table& tb, const FaultSettings& f,
                        std::size_t objects, std::string_view whose) {
  const int object = f.dropout.object;
  if (!f.any || object < 0 || static_cast<std::size_t>(object) < objects) return;
  const Table dropout = r.table(tb, "dropout");
  const std::string ids = objects == 0 ? std::string("none; -1: all")
                                       : fmt::format("ids 0 to {}; -1: all", objects - 1);
  r.fail(Reader::line(dropout, "object"), join(dropout.path, "object"),
         fmt::format("object {} is not one of {} {} objects ({})", object, whose, objects, ids));
}

void check_fault_speed(const Reader& r, const Table& tb, const FaultSettings& f, double fastest,
                       std::string_view whose) {
  const double v = fastest * f.speed_factor;
  if (!f.any || v <= limits::kSpeed.upper) return;
  r.fail(
      Reader::line(tb, "speed_factor"), join(tb.path, "speed_factor"),
      fmt::format("{} makes {} fastest object ({} m/s) move at {} m/s, above the limit of {} m/s",
                  f.speed_factor, whose, fastest, v, limits::kSpeed.upper));
}

void check_fault_objects(const Reader& r, const Table& top, const Scenario& s) {
  if (!s.faults.any) return;
  const Table tb = r.table(top, "faults");
  check_fault_object(r, tb, s.faults, s.objects.size(), "the scenario's");
  double fastest = s.random.count > 0 ? s.random.speed_max : 0.0;
  for (const Cylinder& c : s.objects) fastest = std::max(fastest, c.speed_bound());
  check_fault_speed(r, tb, s.faults, fastest, "the scenario's");
  // A motion model's path is timed by its own bounds; only straight lines are sped up.
  if (s.faults.speed_factor == 1.0) return;
  const auto moves = std::find_if(s.objects.begin(), s.objects.end(), [](const Cylinder& c) {
    return !c.path.empty() || c.reactive();
  });
  if (moves != s.objects.end() || (s.random.motion && s.random.count > 0))
    r.fail(Reader::line(tb, "speed_factor"), join(tb.path, "speed_factor"),
           moves != s.objects.end()
               ? fmt::format("speeds up straight-line objects only; object {} follows a motion "
                             "model",
                             moves->id)
               : std::string("speeds up straight-line objects only; [random.motion] moves the "
                             "drawn ones"));
}

}  // namespace rmpc::sim
