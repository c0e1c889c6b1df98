#include "rmpc/campaign/campaign_spec.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "rmpc/config/config_error.h"
#include "rmpc/config/fnv1a.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/config/toml_reader.h"
#include "rmpc/sim/drawn_motion_reader.h"
#include "rmpc/sim/fault_reader.h"
#include "rmpc/sim/random_stream.h"

namespace rmpc::campaign {
namespace {

namespace limits = config::limits;
using config::PlausibleRange;
using config::toml_reader::join;
using config::toml_reader::line_of;
using config::toml_reader::Reader;
using config::toml_reader::Table;
using model::Interval;
using sim::FamilyKind;

// [min, max] within a plausible range; min above max (an empty range) is refused.
Interval range_in(const Reader& r, const Table& tb, std::string_view key,
                  const PlausibleRange& plausible) {
  const auto [lo, hi] = r.numbers_in<2>(tb, key, {"min", "max"}, plausible);
  if (lo > hi)
    r.fail(Reader::line(tb, key), join(tb.path, key),
           fmt::format("min {} is above max {}: the range is empty", lo, hi));
  return Interval{lo, hi};
}

Interval positive_range(const Reader& r, const Table& tb, std::string_view key,
                        const PlausibleRange& plausible) {
  const Interval i = range_in(r, tb, key, plausible);
  r.positive(tb, key, i.lower);
  return i;
}

void read_count(const Reader& r, const Table& tb, sim::ObjectFamily& f) {
  const PlausibleRange objects{0.0, static_cast<double>(limits::kMaxObjects), false, "objects"};
  const Interval c = range_in(r, tb, "count", objects);
  for (const double v : {c.lower, c.upper})
    if (v != std::floor(v))
      r.fail(Reader::line(tb, "count"), join(tb.path, "count"),
             fmt::format("{} is not a whole number of objects", v));
  f.count_min = static_cast<int>(c.lower);
  f.count_max = static_cast<int>(c.upper);
}

// speed and miss_distance, for the kinds that walk a line.
void read_walk(const Reader& r, const Table& tb, const sim::Scenario& base, sim::ObjectFamily& f) {
  f.speed = positive_range(r, tb, "speed", limits::kSpeed);
  f.miss = range_in(r, tb, "miss_distance", limits::kNonNegativeLength);
  if (!(f.miss.upper < base.detection_radius))
    r.fail(Reader::line(tb, "miss_distance"), join(tb.path, "miss_distance"),
           fmt::format("max {} is not below the base scenario's detection radius {}", f.miss.upper,
                       base.detection_radius));
}

std::vector<sim::StandingNear> read_near(const Reader& r, const Table& tb) {
  const toml::node& n = r.require(tb, "near", "key");
  const std::string path = join(tb.path, "near");
  const auto* a = n.as_array();
  if (a == nullptr || a->empty())
    r.fail(line_of(n), path, "expected a non-empty array of \"pick\", \"place\", \"path\"");
  std::vector<sim::StandingNear> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = (*a)[i];
    const auto* s = e.as_string();
    const std::string v = s ? s->get() : std::string();
    if (v == "pick")
      out.push_back(sim::StandingNear::kPick);
    else if (v == "place")
      out.push_back(sim::StandingNear::kPlace);
    else if (v == "path")
      out.push_back(sim::StandingNear::kPath);
    else
      r.fail(line_of(e), fmt::format("{}[{}]", path, i),
             "expected \"pick\", \"place\" or \"path\"");
  }
  return out;
}

control::Phase read_phase(const Reader& r, const Table& tb) {
  const std::string name = r.string(tb, "phase");
  using control::Phase;
  for (Phase p : {Phase::kApproach, Phase::kDescend, Phase::kPick, Phase::kLift, Phase::kTransfer,
                  Phase::kPlace, Phase::kReturn})
    if (name == control::phase_name(p)) return p;
  r.fail(Reader::line(tb, "phase"), join(tb.path, "phase"),
         fmt::format("unknown phase '{}' (expected one of: approach, descend, pick, lift, "
                     "transfer, place, return)",
                     name));
}

FamilyKind read_kind(const Reader& r, const Table& tb) {
  const std::string kind = r.string(tb, "kind");
  const std::pair<const char*, FamilyKind> kinds[] = {
      {"crossing", FamilyKind::kCrossing}, {"crowd", FamilyKind::kCrowd},
      {"tall", FamilyKind::kTall},         {"standing", FamilyKind::kStanding},
      {"late", FamilyKind::kLate},         {"phased", FamilyKind::kPhased}};
  for (const auto& [name, k] : kinds)
    if (kind == name) return k;
  r.fail(Reader::line(tb, "kind"), join(tb.path, "kind"),
         fmt::format("unknown kind '{}' (expected one of: crossing, crowd, tall, standing, late, "
                     "phased)",
                     kind));
}

// Each kind's keys, the optional sensor settings, faults and monitor included.
void expect_family_keys(const Reader& r, const Table& tb, FamilyKind kind) {
  switch (kind) {
    case FamilyKind::kCrossing:
      return r.expect_keys(tb, {"name", "kind", "count", "start", "radius", "height", "speed",
                                "miss_distance", "station_clearance", "motion", "sensor_delay",
                                "sensor_error_scale", "faults", "monitor"});
    case FamilyKind::kCrowd:
      return r.expect_keys(
          tb, {"name", "kind", "count", "start", "radius", "height", "speed", "miss_distance",
               "spread", "sensor_delay", "sensor_error_scale", "faults", "monitor"});
    case FamilyKind::kTall:
      return r.expect_keys(
          tb, {"name", "kind", "count", "start", "radius", "height_above", "speed", "miss_distance",
               "motion", "sensor_delay", "sensor_error_scale", "faults", "monitor"});
    case FamilyKind::kStanding:
      return r.expect_keys(
          tb, {"name", "kind", "count", "start", "radius", "height", "near", "distance", "duration",
               "sensor_delay", "sensor_error_scale", "faults", "monitor"});
    case FamilyKind::kLate:
      return r.expect_keys(
          tb, {"name", "kind", "count", "start", "radius", "height", "speed", "miss_distance",
               "appear_radius", "sensor_delay", "sensor_error_scale", "faults", "monitor"});
    case FamilyKind::kPhased:
      return r.expect_keys(
          tb, {"name", "kind", "count", "radius", "height", "speed", "miss_distance", "phase",
               "offset", "sensor_delay", "sensor_error_scale", "faults", "monitor"});
  }
}

void read_kind_keys(const Reader& r, const Table& tb, const sim::Scenario& base,
                    sim::ObjectFamily& f) {
  if (f.kind != FamilyKind::kPhased) f.start = range_in(r, tb, "start", limits::kDuration);
  f.radius = positive_range(r, tb, "radius", limits::kLength);
  if (f.kind == FamilyKind::kTall)
    f.height = range_in(r, tb, "height_above", limits::kNonNegativeLength);
  else
    f.height = positive_range(r, tb, "height", limits::kLength);
  if (f.kind != FamilyKind::kStanding) read_walk(r, tb, base, f);
  switch (f.kind) {
    case FamilyKind::kCrossing:
      f.station_clearance = r.number_in(tb, "station_clearance", limits::kNonNegativeLength);
      break;
    case FamilyKind::kCrowd:
      f.spread = r.number_in(tb, "spread", limits::kNonNegativeLength);
      break;
    case FamilyKind::kTall:
      break;
    case FamilyKind::kStanding:
      f.near = read_near(r, tb);
      f.distance = range_in(r, tb, "distance", limits::kNonNegativeLength);
      f.duration = positive_range(r, tb, "duration", limits::kDuration);
      break;
    case FamilyKind::kLate:
      f.appear_radius = positive_range(r, tb, "appear_radius", limits::kLength);
      if (!(f.appear_radius.upper < base.detection_radius))
        r.fail(Reader::line(tb, "appear_radius"), join(tb.path, "appear_radius"),
               fmt::format("max {} is not inside the base scenario's detection radius {}",
                           f.appear_radius.upper, base.detection_radius));
      if (!(f.miss.upper < f.appear_radius.lower))
        r.fail(Reader::line(tb, "miss_distance"), join(tb.path, "miss_distance"),
               fmt::format("max {} is not below appear_radius's min {}", f.miss.upper,
                           f.appear_radius.lower));
      break;
    case FamilyKind::kPhased:
      f.phase = read_phase(r, tb);
      f.offset = range_in(r, tb, "offset", limits::kTimeOffset);
      break;
  }
}

// The scenario's [faults] reader; a dropout's object must be one that every run draws, and the
// family's fastest object no faster than allowed at speed_factor.
sim::FaultSettings read_family_faults(const Reader& r, const Table& family,
                                      const sim::ObjectFamily& objects) {
  const Table tb = r.table(family, "faults");
  sim::FaultSettings f = sim::read_fault_table(r, tb);
  const bool fixed = objects.count_min == objects.count_max;
  sim::check_fault_object(r, tb, f, static_cast<std::size_t>(objects.count_min),
                          fixed ? "the family's" : "the family's (at fewest)");
  const bool walks = objects.kind != sim::FamilyKind::kStanding;
  sim::check_fault_speed(r, tb, f, walks ? objects.speed.upper : 0.0, "the family's");
  return f;
}

bool valid_name(std::string_view name) {
  return !name.empty() && name.size() <= limits::kMaxNameLength &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '-' || c == '_';
         });
}

Family read_family(const Reader& r, const Table& tb, const CampaignSpec& spec) {
  Family f;
  f.objects.kind = read_kind(r, tb);
  expect_family_keys(r, tb, f.objects.kind);
  f.name = r.string(tb, "name");
  if (!valid_name(f.name))
    r.fail(Reader::line(tb, "name"), join(tb.path, "name"),
           fmt::format("'{}' may hold only letters, digits, '-' and '_'", f.name));
  for (const Family& other : spec.families)
    if (other.name == f.name)
      r.fail(Reader::line(tb, "name"), join(tb.path, "name"),
             fmt::format("a family named '{}' is already defined", f.name));
  read_count(r, tb, f.objects);
  read_kind_keys(r, tb, spec.base, f.objects);
  if (tb.t.get("motion") != nullptr)
    f.objects.motion = sim::read_drawn_motion_table(r, r.table(tb, "motion"), spec.base,
                                                    f.objects.count_max, f.objects.speed.lower);
  if (tb.t.get("sensor_delay") != nullptr)
    f.sensor_delay = range_in(r, tb, "sensor_delay", limits::kDuration);
  if (tb.t.get("sensor_error_scale") != nullptr)
    f.sensor_error_scale = r.number_in(tb, "sensor_error_scale", limits::kFraction);
  if (tb.t.get("faults") != nullptr) f.faults = read_family_faults(r, tb, f.objects);
  if (tb.t.get("monitor") != nullptr)
    f.monitor = sim::read_monitor_table(r, r.table(tb, "monitor"));
  // A drawing the ranges do not allow (a station clearance no path keeps), or a run beyond the
  // limits with the most objects the family may draw, is found here, at the family, rather than
  // in a run of some later seed.
  try {
    sim::Scenario most = run_scenario(spec, f, spec.first_seed);
    most.objects.resize(static_cast<std::size_t>(f.objects.count_max));
    if (const auto excess = sim::run_limit_excess(most)) r.fail(line_of(tb.t), tb.path, *excess);
  } catch (const std::invalid_argument& e) {
    r.fail(line_of(tb.t), tb.path, e.what());
  }
  return f;
}

// Each once; a "+monitor" one only with the spec's [monitor] table.
std::vector<std::string> read_controllers(const Reader& r, const Table& top, bool monitor) {
  constexpr const char* kNames = "\"rmpc\", \"ssm\", \"rmpc+monitor\" or \"ssm+monitor\"";
  const toml::node& n = r.require(top, "controllers", "key");
  const auto* a = n.as_array();
  if (a == nullptr || a->empty())
    r.fail(line_of(n), "controllers", fmt::format("expected a non-empty array of {}", kNames));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = (*a)[i];
    const auto* s = e.as_string();
    const std::string v = s ? s->get() : std::string();
    const std::string key = fmt::format("controllers[{}]", i);
    const std::string_view base = base_controller(v);
    if (base != "rmpc" && base != "ssm")
      r.fail(line_of(e), key, fmt::format("expected {}", kNames));
    if (base != v && !monitor)
      r.fail(
          line_of(e), key,
          fmt::format("'{}' needs the spec's [monitor] table (the safety monitor's settings)", v));
    if (std::find(out.begin(), out.end(), v) != out.end())
      r.fail(line_of(e), key, fmt::format("'{}' is listed twice", v));
    out.push_back(v);
  }
  return out;
}

void read_base(const Reader& r, const Table& top, const std::filesystem::path& base_dir,
               CampaignSpec& spec) {
  const std::string name = r.string(top, "base");
  spec.base_file = (base_dir / name).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.base_file, ec))
    r.fail(Reader::line(top, "base"), "base",
           fmt::format("scenario file {} {}", spec.base_file.string(),
                       std::filesystem::exists(spec.base_file, ec) ? "is not a regular file"
                                                                   : "does not exist"));
  spec.base_text = config::toml_reader::read_file(spec.base_file);
  spec.base = sim::parse_scenario(spec.base_text, spec.base_file.string(),
                                  spec.base_file.parent_path());  // its errors name its file
  spec.assumed_max_speed = spec.base.random.speed_max;
  for (std::size_t i = 0; i < spec.base.listed_objects; ++i)
    spec.assumed_max_speed = std::max(spec.assumed_max_speed, spec.base.objects[i].v.norm());
}

CampaignSpec read(const Reader& r, const toml::table& root, const std::filesystem::path& base_dir) {
  CampaignSpec spec;
  const Table top{root, ""};
  r.expect_keys(top, {"name", "base", "first_seed", "seeds", "controllers", "families", "monitor"});
  spec.name = r.string(top, "name");
  read_base(r, top, base_dir, spec);
  // The monitor is a controller's, so that a campaign compares a controller with and without it
  // on the same runs: a base scenario's own would be under every controller.
  if (spec.base.monitor)
    r.fail(Reader::line(top, "base"), "base",
           fmt::format("{} has a [monitor] table: move it into the spec and name the controllers "
                       "'rmpc+monitor' or 'ssm+monitor'",
                       spec.base_file.string()));
  if (top.t.contains("monitor")) spec.monitor = sim::read_monitor_table(r, r.table(top, "monitor"));
  spec.first_seed = r.unsigned_integer(top, "first_seed");
  spec.seeds = r.integer_in(top, "seeds", 1, static_cast<int>(limits::kMaxBatch));
  // Seeds are stored as SQLite's signed 64-bit integers.
  if (spec.first_seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) -
                            static_cast<std::uint64_t>(spec.seeds))
    r.fail(Reader::line(top, "first_seed"), "first_seed",
           fmt::format("{} leaves no room for {} seeds below 2^63", spec.first_seed, spec.seeds));
  spec.controllers = read_controllers(r, top, spec.monitor.has_value());
  const auto families = r.tables(top, "families");
  if (families.empty()) r.fail(Reader::line(top, "families"), "families", "no family is defined");
  for (const Table& f : families) spec.families.push_back(read_family(r, f, spec));
  return spec;
}

}  // namespace

const Family& reference_family() {
  static const Family reference = [] {
    Family f;
    f.name = kReferenceFamily;
    f.objects.count_min = f.objects.count_max = 0;
    return f;
  }();
  return reference;
}

sim::Scenario run_scenario(const CampaignSpec& spec, const Family& family, std::uint64_t seed) {
  sim::Scenario sc = spec.base;
  const std::uint64_t run_seed = sim::derived_seed(config::fnv1a(family.name), seed);
  sc.name = fmt::format("{}/{}/{}", spec.base.name, family.name, seed);
  sc.objects = family.name == kReferenceFamily
                   ? std::vector<sim::Cylinder>{}
                   : sim::draw_family(family.objects, sc, sim::derived_seed(run_seed, 0));
  sc.listed_objects = sc.objects.size();
  sc.random.count = 0;
  sc.random.seed = seed;
  sc.sensor.seed = sim::derived_seed(run_seed, 1);
  if (family.sensor_delay) {
    sc.sensor.delay_min = family.sensor_delay->lower;
    sc.sensor.delay_max = family.sensor_delay->upper;
  }
  if (family.sensor_error_scale) sc.sensor.error_scale = *family.sensor_error_scale;
  if (family.faults) sc.faults = *family.faults;
  return sc;
}

sim::Scenario run_scenario(const CampaignSpec& spec, const Family& family, std::uint64_t seed,
                           std::string_view controller) {
  sim::Scenario sc = run_scenario(spec, family, seed);
  if (base_controller(controller) != controller) {
    if (!spec.monitor)
      throw std::invalid_argument(fmt::format(
          "campaign '{}': '{}' needs the spec's [monitor] table", spec.name, controller));
    sc.monitor = family.monitor ? family.monitor : spec.monitor;
  }
  return sc;
}

std::string_view base_controller(std::string_view controller) {
  if (controller.ends_with(kMonitorSuffix)) controller.remove_suffix(kMonitorSuffix.size());
  return controller;
}

CampaignSpec parse_campaign_spec(std::string_view toml_text, std::string_view source_name,
                                 const std::filesystem::path& base_dir) {
  const Reader r{std::string(source_name)};
  const toml::table root = r.parse(toml_text);
  CampaignSpec spec = read(r, root, base_dir);
  spec.text = std::string(toml_text);
  return spec;
}

CampaignSpec load_campaign_spec(const std::filesystem::path& path) {
  return parse_campaign_spec(config::toml_reader::read_file(path), path.string(),
                             path.parent_path());
}

}  // namespace rmpc::campaign
