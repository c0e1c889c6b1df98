// The RMPC's plans of a run (plan_csv.h), written, and read back as data a program wrote: every
// plan at a sample of the run, in time order, steps 1..N with one N, one at each sample whose
// solve the run used.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "csv_line_reader.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/sim/plan_csv.h"
#include "written_file.h"

namespace rmpc::sim {
namespace {

namespace limits = config::limits;

constexpr std::string_view kPlanHeader = "t,step,p4x,p4y,p4z";

void read_plan_header(CsvLineReader& in) {
  if (!in.next()) in.fail_file("empty file, not the plans of rmpc simulate");
  if (in.line() == kPlanHeader) return;
  const std::vector<std::string_view> header = in.fields(in.line(), ',', kMaxCsvColumns);
  for (std::string_view name : split(kPlanHeader, ','))
    if (std::find(header.begin(), header.end(), name) == header.end())
      in.fail(fmt::format("no column '{}'", name));
  in.fail(fmt::format("the header must be '{}'", kPlanHeader));
}

// The sample of the run whose time `text` is.
std::size_t sample_at(const CsvLineReader& in, std::string_view text, const RunResult& r) {
  const double t = in.number_in(text, "column t", limits::kDuration);
  const double k = std::round(t / r.dt);
  if (!(k >= 0.0 && k < static_cast<double>(r.samples.size())) ||
      std::abs(r.samples[static_cast<std::size_t>(k)].t - t) > 1e-6 * r.dt)
    in.fail(fmt::format("column t: {} is not a sample of the run", quoted(text)));
  return static_cast<std::size_t>(k);
}

// A plan that ends must have as many steps as the first (the horizon is the run's).
void check_plan_length(const CsvLineReader& in, const RunResult& r) {
  const PlanRecord& plan = r.plans.back();
  const std::size_t n = r.plans.front().p4.size();
  if (plan.p4.size() != n)
    in.fail_file(fmt::format(
        "the plan at t = {} s has {} steps, the first plan {}: every plan covers the horizon "
        "(the file cut or changed?)",
        r.samples[plan.sample].t, plan.p4.size(), n));
}

// Every sample whose solve the RMPC used (its iterations recorded, no fallback) has its plan: a
// file cut where a plan ends, or a plan removed, is found here. (A solve of no iteration, its
// warm start already optimal, reads back as none, so a plan alone proves nothing.)
void check_plans_cover_solves(const CsvLineReader& in, const RunResult& r) {
  std::size_t next = 0;  // the first plan not yet matched
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const bool has = next < r.plans.size() && r.plans[next].sample == k;
    if (r.samples[k].solved && !r.samples[k].fallback && !has)
      in.fail_file(
          fmt::format("no plan at t = {} s, where the run used a solve (the file cut or changed?)",
                      r.samples[k].t));
    if (has) ++next;
  }
}

}  // namespace

void read_plan_csv(const std::filesystem::path& path, RunResult& r) {
  CsvLineReader in(path);
  read_plan_header(in);
  r.plans.clear();
  while (in.next()) {
    const std::vector<std::string_view> f = in.cells(5);
    const std::size_t sample = sample_at(in, f[0], r);
    if (r.plans.empty() || r.plans.back().sample != sample) {
      if (!r.plans.empty() && r.plans.back().sample > sample)
        in.fail(fmt::format("column t: {} goes back in time", quoted(f[0])));
      if (!r.plans.empty()) check_plan_length(in, r);
      r.plans.push_back(PlanRecord{sample, {}});
    }
    std::vector<Eigen::Vector3d>& p4 = r.plans.back().p4;
    const auto step =
        static_cast<std::size_t>(in.integer_in(f[1], "column step", 1, limits::kMaxHorizon));
    if (step != p4.size() + 1)
      in.fail(fmt::format("column step: {} where step {} of the plan at t = {} s comes",
                          quoted(f[1]), p4.size() + 1, r.samples[sample].t));
    p4.emplace_back(in.number_in(f[2], "column p4x", limits::kCoordinate),
                    in.number_in(f[3], "column p4y", limits::kCoordinate),
                    in.number_in(f[4], "column p4z", limits::kCoordinate));
  }
  if (!r.plans.empty()) check_plan_length(in, r);
  check_plans_cover_solves(in, r);
}

void write_plan_csv(const std::filesystem::path& path, const RunResult& r) {
  WrittenFile f = open_for_writing(path);
  fmt::print(f.get(), "t,step,p4x,p4y,p4z\n");
  for (const PlanRecord& plan : r.plans)
    for (std::size_t j = 0; j < plan.p4.size(); ++j)
      fmt::print(f.get(), "{},{},{},{},{}\n", r.samples.at(plan.sample).t, j + 1, plan.p4[j].x(),
                 plan.p4[j].y(), plan.p4[j].z());
  close_written(std::move(f), path);
}

std::filesystem::path plan_csv_path(const std::filesystem::path& run_csv) {
  std::filesystem::path p = run_csv;
  return p.replace_extension(".plan.csv");
}

}  // namespace rmpc::sim
