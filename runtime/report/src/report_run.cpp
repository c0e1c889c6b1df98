#include "rmpc/report/report_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/summary_statistics.h"

namespace rmpc::report {
namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t begin = 0;;) {
    const std::size_t end = line.find(',', begin);
    out.push_back(line.substr(begin, end == std::string_view::npos ? end : end - begin));
    if (end == std::string_view::npos) return out;
    begin = end + 1;
  }
}

}  // namespace

void load_dense_trajectory(const std::filesystem::path& csv, ReportRun& out) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", csv.string()));
  std::string line;
  int number = 0;
  const auto fail = [&](std::string_view what) {
    throw std::runtime_error(fmt::format("{}:{}: {}", csv.string(), number, what));
  };
  if (!std::getline(in, line)) fail("empty file, not a dense trajectory of rmpc validate");
  ++number;
  const std::vector<std::string_view> header = split(line);
  std::size_t col[3];
  const char* names[3] = {"t", "p4z", "clearance"};
  for (int c = 0; c < 3; ++c) {
    const auto it = std::find(header.begin(), header.end(), names[c]);
    if (it == header.end())
      fail(fmt::format("no column '{}' (rmpc validate --dense-csv)", names[c]));
    col[c] = static_cast<std::size_t>(it - header.begin());
  }
  std::vector<double>* into[3] = {&out.dense_t, &out.dense_p4z, &out.dense_clearance};
  for (auto* v : into) v->clear();
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string_view> f = split(line);
    if (f.size() != header.size())
      fail(fmt::format("{} values, the header has {} columns (truncated?)", f.size(),
                       header.size()));
    for (int c = 0; c < 3; ++c) {
      const std::string_view text = f[col[c]];
      double v = std::numeric_limits<double>::infinity();
      if (text != "inf") {
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || text.empty())
          fail(fmt::format("column {}: '{}' is not a number", names[c], text));
      }
      into[c]->push_back(v);
    }
  }
  if (out.dense_t.empty()) fail("truncated: no points after the header");
  const double end = out.run.t_final + 1e-9;
  if (out.dense_t.front() < -1e-9 || out.dense_t.back() > end)
    throw std::runtime_error(fmt::format(
        "{}: the trajectory spans {} to {} s, the run {} 0 to {} s: the dense file of another run?",
        csv.string(), out.dense_t.front(), out.dense_t.back(), out.file.string(), out.run.t_final));
  out.dense_file = csv;
}

ReportRun load_report_run(const std::filesystem::path& csv, const sim::Scenario& sc) {
  ReportRun out;
  out.file = csv;
  out.run = sim::read_run_csv(csv);
  sim::RunResult& r = out.run;
  try {
    sim::check_run_matches(sim::scenario_of_run(sc, r), r);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", csv.string(), e.what()));
  }
  const std::filesystem::path plans = sim::plan_csv_path(csv);
  if (std::filesystem::exists(plans)) {
    out.plan_file = plans;
    sim::read_plan_csv(plans, r);
  }
  // The outcome is in the file (read_run_csv); what the samples give is computed here.
  sim::fill_sample_statistics(r, model::end_effector(sc.arm.links, r.x_final), r.dt);
  return out;
}

}  // namespace rmpc::report
