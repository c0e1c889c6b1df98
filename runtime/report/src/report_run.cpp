#include "rmpc/report/report_run.h"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "rmpc/config/plausible_range.h"
#include "rmpc/sim/csv_columns.h"
#include "rmpc/sim/plan_csv.h"
#include "rmpc/sim/run_cell_ranges.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "rmpc/sim/run_matches.h"
#include "rmpc/sim/summary_statistics.h"

namespace rmpc::report {

void load_dense_trajectory(const std::filesystem::path& csv, ReportRun& out) {
  namespace limits = config::limits;
  auto columns = sim::read_csv_columns(csv,
                                       {{"t", limits::kDuration},
                                        {"p4z", limits::kCoordinate},
                                        {"clearance", sim::kClearance, true}},
                                       "rmpc validate --dense-csv");
  out.dense_t = std::move(columns[0]);
  out.dense_p4z = std::move(columns[1]);
  out.dense_clearance = std::move(columns[2]);
  if (out.dense_t.empty())
    throw std::runtime_error(
        fmt::format("{}: truncated: no points after the header", csv.string()));
  for (std::size_t i = 1; i < out.dense_t.size(); ++i)
    if (!(out.dense_t[i] > out.dense_t[i - 1]))
      throw std::runtime_error(fmt::format("{}:{}: column t: {} s does not follow {} s",
                                           csv.string(), i + 2, out.dense_t[i],
                                           out.dense_t[i - 1]));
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
    sim::check_run_matches(sim::scenario_of_run(sc, r), r);  // its message names the file
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  const std::filesystem::path plans = sim::plan_csv_path(csv);
  if (std::filesystem::exists(plans)) {
    out.plan_file = plans;
    sim::read_plan_csv(plans, r);
  }
  const std::filesystem::path events = sim::events_csv_path(csv);
  if (std::filesystem::exists(events)) {
    out.events_file = events;
    sim::read_events_csv(events, r);
  }
  // The outcome is in the file (read_run_csv); what the samples give is computed here.
  sim::fill_sample_statistics(r, model::end_effector(sc.arm.links, r.x_final), r.dt);
  return out;
}

}  // namespace rmpc::report
