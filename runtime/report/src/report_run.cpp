#include "rmpc/report/report_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/summary_statistics.h"

namespace rmpc::report {
namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0;;) {
    const std::size_t end = line.find(',', begin);
    fields.push_back(line.substr(begin, end == std::string_view::npos ? end : end - begin));
    if (end == std::string_view::npos) return fields;
    begin = end + 1;
  }
}

double number(std::string_view text, const std::filesystem::path& file, int line,
              std::string_view column) {
  char* end = nullptr;
  const std::string s(text);
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0')
    throw std::runtime_error(
        fmt::format("{}:{}: column {}: '{}' is not a number", file.string(), line, column, text));
  return v;
}

// <run>.plan.csv: t, step, p4x, p4y, p4z (found by name; more columns are allowed), one row per
// planned step; rows of one sample are consecutive, and t is that of a sample of the run.
void read_plans(const std::filesystem::path& file, sim::RunResult& r) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", file.string()));
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(fmt::format("{}: empty file", file.string()));
  const std::vector<std::string_view> header = split(line);
  const auto column = [&](std::string_view name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw std::runtime_error(fmt::format("{}:1: no column '{}'", file.string(), name));
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t ct = column("t"), cx = column("p4x"), cy = column("p4y"), cz = column("p4z");
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string_view> f = split(line);
    if (f.size() != header.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} values, the header has {} columns (truncated?)", file.string(), n,
                      f.size(), header.size()));
    const double t = number(f[ct], file, n, "t");
    const double k = std::round(t / r.dt);
    if (!(k >= 0.0 && k < static_cast<double>(r.samples.size())) ||
        std::abs(r.samples[static_cast<std::size_t>(k)].t - t) > 1e-6 * r.dt)
      throw std::runtime_error(
          fmt::format("{}:{}: t = {} is not a sample of the run", file.string(), n, f[ct]));
    const auto sample = static_cast<std::size_t>(k);
    if (r.plans.empty() || r.plans.back().sample != sample) {
      if (!r.plans.empty() && r.plans.back().sample > sample)
        throw std::runtime_error(
            fmt::format("{}:{}: t = {} goes back in time", file.string(), n, f[ct]));
      r.plans.push_back(sim::PlanRecord{sample, {}});
    }
    r.plans.back().p4.emplace_back(number(f[cx], file, n, "p4x"), number(f[cy], file, n, "p4y"),
                                   number(f[cz], file, n, "p4z"));
  }
}

bool within(const config::JointBounds& b, const model::Joints<double>& v) {
  constexpr double kTolerance = 1e-9;  // as the simulator counts them
  return (v.array() >= b.lower().array() - kTolerance).all() &&
         (v.array() <= b.upper().array() + kTolerance).all();
}

void fill_summary(sim::RunResult& r, const sim::Scenario& sc) {
  sim::RunSummary& s = r.summary;
  const auto max_samples = static_cast<std::size_t>(std::ceil(sc.max_time / r.dt - 1e-9));
  s.task_done = r.samples.size() < max_samples;
  s.completion_time = s.task_done ? r.t_final : std::numeric_limits<double>::quiet_NaN();
  s.simulated_time = r.t_final;
  s.min_clearance = std::numeric_limits<double>::infinity();
  s.collisions = 0;
  bool in_contact = false;
  for (const sim::Sample& k : r.samples) {
    s.min_clearance = std::min(s.min_clearance, k.clearance);
    if (k.clearance <= 0.0 && !in_contact) ++s.collisions;
    in_contact = k.clearance <= 0.0;
    s.joint_bound_violations += within(sc.arm.joint_bounds, k.x) ? 0 : 1;
    s.rate_bound_violations += within(sc.arm.rate_bounds, k.u) ? 0 : 1;
  }
  sim::fill_sample_statistics(r, model::end_effector(sc.arm.links, r.x_final), r.dt);
}

}  // namespace

ReportRun load_report_run(const std::filesystem::path& csv, const sim::Scenario& sc) {
  ReportRun out;
  out.file = csv;
  out.run = sim::read_run_csv(csv);
  sim::RunResult& r = out.run;
  const std::string expected = config::arm_fingerprint(sc.arm);
  if (r.arm_fingerprint != expected)
    throw std::runtime_error(fmt::format(
        "{}: a run of arm '{}' (arm_fingerprint {}), but the scenario's arm is '{}' ({}): "
        "simulate it again with this scenario",
        csv.string(), r.arm, r.arm_fingerprint, sc.arm.name, expected));
  if (r.scenario != sc.name)
    throw std::runtime_error(
        fmt::format("{}: a run of scenario '{}', not of '{}'", csv.string(), r.scenario, sc.name));
  if (r.object_count != sc.objects.size())
    throw std::runtime_error(fmt::format("{}: {} objects, the scenario '{}' has {}", csv.string(),
                                         r.object_count, sc.name, sc.objects.size()));
  if (std::abs(r.dt - sc.arm.dt) > 1e-12 || std::abs(r.link_radius - sc.link_radius) > 1e-12)
    throw std::runtime_error(
        fmt::format("{}: dt = {} and link_radius = {}, the scenario '{}' has {} and {}",
                    csv.string(), r.dt, r.link_radius, sc.name, sc.arm.dt, sc.link_radius));
  const std::filesystem::path plans = sim::plan_csv_path(csv);
  if (std::filesystem::exists(plans)) {
    out.plan_file = plans;
    read_plans(plans, r);
  }
  fill_summary(r, sc);
  return out;
}

}  // namespace rmpc::report
