#include "rmpc/report/campaign_report.h"

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "json_writer.h"
#include "rmpc/campaign/campaign_statistics.h"

namespace rmpc::report {
namespace {

using campaign::RunRecord;

// A path as one shell word: quoted unless every character is plainly safe.
std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_-./+=:,@%") == std::string::npos;
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void spread(JsonWriter& w, std::string_view key, const campaign::Spread& s) {
  w.key(key);
  w.begin_object();
  w.field("n", s.n);
  w.field("median", s.median);
  w.field("p90", s.p90);
  w.field("worst", s.worst);
  w.end_object();
}

// Contacts, stops and fallbacks by cause, monitor interventions, faults (print_causes_table).
void causes(JsonWriter& w, const campaign::FamilyStatistics& s) {
  w.field("collisions", s.collisions);
  w.field("unavoidable", s.unavoidable);
  w.key("stops_by");
  w.begin_object();
  w.field("at_base", s.stops_by.at_base);
  w.field("critical", s.stops_by.critical);
  w.field("object_lost", s.stops_by.object_lost);
  w.field("never_valid", s.stops_by.never_valid);
  w.end_object();
  w.key("fallbacks_by");
  w.begin_object();
  w.field("failed", s.fallbacks_by.failed);
  w.field("over_time", s.fallbacks_by.over_time);
  w.field("over_iterations", s.fallbacks_by.over_iterations);
  w.field("injected", s.fallbacks_by.injected);
  w.end_object();
  w.field("monitor_interventions", s.monitor_interventions);
  w.field("ended_blocked", s.ended_blocked);
  w.field("ended_stopped", s.ended_stopped);
  w.field("blocks", s.blocks);
  w.field("faults_injected", s.faults_injected);
  w.field("measurements_rejected", s.measurements_rejected);
  w.field("prediction_misses", s.prediction_misses);
}

void statistics(JsonWriter& w, const std::vector<campaign::FamilyStatistics>& rows) {
  w.key("statistics");
  w.begin_array();
  for (const campaign::FamilyStatistics& s : rows) {
    w.begin_object();
    w.field("family", s.family);
    w.field("controller", s.controller);
    w.field("runs", s.runs);
    w.field("collided", s.collided);
    w.field("collision_upper", s.collision_upper);
    w.field("struck", s.struck);
    spread(w, "completion", s.completion);
    spread(w, "ratio", s.ratio);
    spread(w, "lost", s.lost);
    spread(w, "lost_ratio", s.lost_ratio);
    w.field("fallbacks", s.fallbacks);
    w.field("stops", s.stops);
    w.field("unfinished", s.unfinished);
    w.field("beyond_assumed_speed", s.beyond_assumed_speed);
    w.field("least_clearance", s.least_clearance);  // null: no object was ever present
    causes(w, s);
    w.end_object();
  }
  w.end_array();
}

// Each run's completion time over the baseline's, as campaign_statistics pairs them.
std::map<std::pair<std::string, std::int64_t>, double> baseline_times(
    std::span<const RunRecord> records) {
  std::map<std::pair<std::string, std::int64_t>, double> out;
  for (const RunRecord& r : records)
    if (r.controller == "ssm" && r.done) out[{r.family, r.seed}] = r.completion_time;
  return out;
}

void runs(JsonWriter& w, std::span<const RunRecord> records,
          const std::filesystem::path& spec_file) {
  const auto baseline = baseline_times(records);
  w.key("runs");
  w.begin_array();
  for (const RunRecord& r : records) {
    w.begin_object();
    w.field("family", r.family);
    w.field("seed", std::to_string(r.seed));  // a string: seeds reach 2^63, beyond a double
    w.field("controller", r.controller);
    for (const campaign::RunColumn& c : campaign::run_columns()) {
      w.key(c.name);
      if (const auto* l = std::get_if<long RunRecord::*>(&c.field))
        w.number(static_cast<double>(r.**l));
      else
        w.number(r.*std::get<double RunRecord::*>(c.field));  // NaN, inf: null
    }
    const auto b = baseline.find({r.family, r.seed});
    w.key("ratio");
    if (r.controller != "ssm" && r.done && b != baseline.end())
      w.number(r.completion_time / b->second);
    else
      w.number(std::numeric_limits<double>::quiet_NaN());
    const ReplayCommands replay = replay_commands(spec_file, r);
    w.field("simulate", replay.simulate);
    w.field("report", replay.report);
    w.end_object();
  }
  w.end_array();
}

}  // namespace

ReplayCommands replay_commands(const std::filesystem::path& spec_file, const RunRecord& r) {
  const std::string run = fmt::format("--spec {} --family {} --seed {}",
                                      shell_word(spec_file.string()), shell_word(r.family), r.seed);
  // Files named after the run; the reference runs' family name is no file name.
  const std::string family =
      r.family == campaign::kReferenceFamily ? std::string("no-objects") : r.family;
  const std::string name = fmt::format("{}-{}-{}", family, r.seed, r.controller);
  return {fmt::format("rmpc simulate {} --controller {} --csv {}.csv", run,
                      shell_word(r.controller), shell_word(name)),
          fmt::format("rmpc report {} --run {}.csv --out {}.html", run, shell_word(name),
                      shell_word(name))};
}

std::string campaign_report_json(const campaign::CampaignSpec& spec,
                                 std::span<const RunRecord> records,
                                 const CampaignReportOptions& options) {
  JsonWriter w;
  w.begin_object();
  w.field("title", options.title);
  w.field("name", spec.name);
  w.field("store_file", options.store_file.string());
  w.field("spec_file", options.spec_file.string());
  w.field("spec_text", spec.text);
  w.field("base_file", spec.base_file.string());
  w.field("base_text", spec.base_text);
  w.field("arm", spec.base.arm.name);
  w.field("same_build", options.same_build);
  w.field("first_seed", std::to_string(spec.first_seed));
  w.field("seeds", spec.seeds);
  w.field("assumed_max_speed", spec.assumed_max_speed);
  w.key("controllers");
  w.begin_array();
  for (const std::string& c : spec.controllers) w.string(c);
  w.end_array();
  w.key("families");
  w.begin_array();
  for (const campaign::Family& f : spec.families) w.string(f.name);
  w.end_array();
  w.field("reference_family", campaign::kReferenceFamily);
  statistics(w, campaign::campaign_statistics(spec, {records.begin(), records.end()}));
  runs(w, records, options.spec_file);
  w.end_object();
  return w.str();
}

}  // namespace rmpc::report
