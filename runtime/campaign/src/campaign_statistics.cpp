#include "rmpc/campaign/campaign_statistics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <tuple>

#include "rmpc/campaign/clopper_pearson.h"
#include "rmpc/sim/sorted_statistics.h"
#include "rmpc/sim/time_lost.h"

namespace rmpc::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kBaseline = "ssm";

Spread spread(std::vector<double> v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) {
    s.median = s.p90 = s.worst = kNaN;
    return s;
  }
  s.median = sim::median(v);
  s.p90 = sim::nearest_rank(v, 0.9);
  s.worst = v.back();  // sorted by the above
  return s;
}

std::string number(double v, int digits) {
  return std::isnan(v) ? std::string("-") : fmt::format("{:.{}f}", v, digits);
}

void add_causes(const RunRecord& r, FamilyStatistics& s) {
  s.collisions += r.collisions;
  s.unavoidable += r.unavoidable_contacts;
  s.stops_by.at_base += r.stops_at_base;
  s.stops_by.critical += r.stops_critical;
  s.stops_by.object_lost += r.stops_object_lost;
  s.stops_by.never_valid += r.stops_never_valid;
  s.fallbacks_by.failed += r.fallbacks_failed;
  s.fallbacks_by.over_time += r.fallbacks_over_time;
  s.fallbacks_by.over_iterations += r.fallbacks_over_iterations;
  s.fallbacks_by.injected += r.fallbacks_injected;
  s.monitor_interventions += r.monitor_interventions;
  s.faults_injected += r.faults_injected;
  s.measurements_rejected += r.measurements_rejected;
  s.ended_blocked += r.ended_blocked ? 1 : 0;
  s.ended_stopped += r.ended_stopped ? 1 : 0;
  s.blocks += r.blocks;
  s.prediction_misses += r.prediction_misses;
  s.with_miss += r.prediction_misses > 0 ? 1 : 0;
}

}  // namespace

std::vector<FamilyStatistics> campaign_statistics(const CampaignSpec& spec,
                                                  const std::vector<RunRecord>& records) {
  std::map<std::pair<std::string, std::int64_t>, double> baseline;  // done baseline runs
  std::map<std::string, double> reference;                          // per controller, if done
  for (const RunRecord& r : records) {
    if (r.controller == kBaseline && r.done) baseline[{r.family, r.seed}] = r.completion_time;
    if (r.family == kReferenceFamily && r.done) reference[r.controller] = r.completion_time;
  }
  std::vector<const Family*> families{&reference_family()};
  for (const Family& f : spec.families) families.push_back(&f);
  std::vector<FamilyStatistics> out;
  for (const Family* f : families)
    for (const std::string& c : spec.controllers) {
      FamilyStatistics s;
      s.family = f->name;
      s.controller = c;
      s.least_clearance = std::numeric_limits<double>::infinity();
      const auto t_ref = reference.find(c);
      const auto b_ref = reference.find(kBaseline);
      std::vector<double> completion, ratio, lost, lost_ratio;
      for (const RunRecord& r : records) {
        if (r.family != f->name || r.controller != c) continue;
        ++s.runs;
        s.collided += r.collisions > 0 ? 1 : 0;
        s.struck += r.struck_while_stopped > 0 ? 1 : 0;
        s.fallbacks += r.fallbacks;
        s.stops += r.stops;
        s.unfinished += r.done ? 0 : 1;
        s.beyond_assumed_speed += r.beyond_assumed_speed ? 1 : 0;
        s.least_clearance = std::min(s.least_clearance, r.min_clearance);
        s.below_floor += r.floor_violations > 0 ? 1 : 0;
        add_causes(r, s);
        if (!r.done) continue;
        completion.push_back(r.completion_time);
        if (t_ref != reference.end()) lost.push_back(r.completion_time - t_ref->second);
        const auto b = baseline.find({r.family, r.seed});
        if (c == kBaseline || b == baseline.end()) continue;
        ratio.push_back(r.completion_time / b->second);
        if (t_ref != reference.end() && b_ref != reference.end())
          if (const auto q =
                  sim::lost_ratio(r.completion_time - t_ref->second, b->second - b_ref->second))
            lost_ratio.push_back(*q);
      }
      s.collision_upper = s.runs > 0 ? clopper_pearson_upper(s.collided, s.runs) : kNaN;
      s.completion = spread(std::move(completion));
      s.ratio = spread(std::move(ratio));
      s.lost = spread(std::move(lost));
      s.lost_ratio = spread(std::move(lost_ratio));
      out.push_back(std::move(s));
    }
  return out;
}

namespace {

// The family and controller columns' widths, for the longest names.
std::pair<std::size_t, std::size_t> column_widths(const std::vector<FamilyStatistics>& rows) {
  std::size_t family = 6, controller = 5;
  for (const FamilyStatistics& s : rows) {
    family = std::max(family, s.family.size());
    controller = std::max(controller, s.controller.size());
  }
  return {family, controller};
}

}  // namespace

void print_campaign_table(std::FILE* out, const std::vector<FamilyStatistics>& rows) {
  const auto [w, cw] = column_widths(rows);
  fmt::print(out,
             "{:<{}} {:<{}} {:>5} {:>9} {:>7} {:>7} {:>21} {:>20} {:>20} {:>13} {:>6} {:>6} "
             "{:>6} {:>5} {:>7}\n",
             "", w, "", cw, "", "runs with", "p(coll)", "struck", "completion (s)", "ratio to ssm",
             "time lost (s)", "lost / ssm's", "fall-", "", "not", "fast", "least");
  fmt::print(out,
             "{:<{}} {:<{}} {:>5} {:>9} {:>7} {:>7} {:>7}{:>7}{:>7} {:>6} {:>6} {:>6} {:>6} {:>6} "
             "{:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>5} {:>7}\n",
             "family", w, "ctrl", cw, "runs", "collision", "<= 95%", "stopped", "median", "p90",
             "worst", "median", "p90", "worst", "median", "p90", "worst", "median", "worst",
             "backs", "stops", "done", "objs", "clear");
  for (const FamilyStatistics& s : rows) {
    const std::string clear =
        std::isinf(s.least_clearance) ? std::string("-") : number(s.least_clearance, 3);
    fmt::print(out,
               "{:<{}} {:<{}} {:>5} {:>9} {:>7} {:>7} {:>7}{:>7}{:>7} {:>6} {:>6} {:>6} {:>6} "
               "{:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>5} {:>7}\n",
               s.family, w, s.controller, cw, s.runs, s.collided, number(s.collision_upper, 4),
               s.struck, number(s.completion.median, 2), number(s.completion.p90, 2),
               number(s.completion.worst, 2), number(s.ratio.median, 3), number(s.ratio.p90, 3),
               number(s.ratio.worst, 3), number(s.lost.median, 2), number(s.lost.p90, 2),
               number(s.lost.worst, 2), number(s.lost_ratio.median, 3),
               number(s.lost_ratio.worst, 3), s.fallbacks, s.stops, s.unfinished,
               s.beyond_assumed_speed, clear);
  }
}

}  // namespace rmpc::campaign

namespace rmpc::campaign {

void print_causes_table(std::FILE* out, const std::vector<FamilyStatistics>& rows) {
  const auto [w, cw] = column_widths(rows);
  const auto slashed = [](std::initializer_list<long> v) {
    std::string text;
    for (const long x : v) text += fmt::format("{}{}", text.empty() ? "" : "/", x);
    return text;
  };
  constexpr const char* kLine =
      "{:<{}} {:<{}} {:>5} {:>10} {:>7} {:>7} {:>7} {:>23} {:>23} {:>7} {:>9} {:>11} {:>14} "
      "{:>6} {:>6} {:>6}\n";
  fmt::print(out, kLine, "", w, "", cw, "", "collisions", "unavoid", "struck", "monitor",
             "stops at base/critical/", "fallbacks failed/time/", "faults", "measures",
             "pred misses", "not done", "block", "below", "ratio");
  fmt::print(out, kLine, "family", w, "ctrl", cw, "runs", "runs/total", "-able", "stopped",
             "interv", "object lost/never valid", "iterations/injected", "injectd", "refused",
             "runs/total", "blkd/stop/time", "-ages", "floor", "median");
  for (const FamilyStatistics& s : rows) {
    const StopCounts& st = s.stops_by;
    const FallbackCounts& fb = s.fallbacks_by;
    const long ran_out = s.unfinished - s.ended_blocked - s.ended_stopped;
    fmt::print(
        out, kLine, s.family, w, s.controller, cw, s.runs, slashed({s.collided, s.collisions}),
        s.unavoidable, s.struck, s.monitor_interventions,
        slashed({st.at_base, st.critical, st.object_lost, st.never_valid}),
        slashed({fb.failed, fb.over_time, fb.over_iterations, fb.injected}), s.faults_injected,
        s.measurements_rejected, slashed({s.with_miss, s.prediction_misses}),
        slashed({s.ended_blocked, s.ended_stopped, ran_out}), s.blocks, s.below_floor,
        number(s.ratio.median, 3));
  }
}

}  // namespace rmpc::campaign
