// report_json: the data a report embeds, as one JSON document that report.js draws: the
// scenario's arm, objects and bounds, and per run its time series (joints, rates, the arm's
// points P2..P4 from the model, modes, solve times, clearance, the objects' truth), its plans,
// the tightened floor under the arm, each object's closest approach, its fault events and the
// summary figures.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "rmpc/report/report_run.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::report {

struct ReportOptions {
  std::string title;
  // Instants (s) of the side and top views; empty: each object's closest approach to the arm.
  std::vector<double> instants;
  // The RMPC's solve budget: in milliseconds, drawn on the solve times, where it is wall-clock;
  // in Ipopt iterations where it is counted so (as in simulation). 0: not that kind.
  double solve_budget_ms = 0.0;
  int solve_budget_iterations = 0;
  // An object counts as under the arm, for the tightened floor of Fig. 4, where its disc grown
  // by the link radius and this margin (the RMPC's footprint margin) touches the arm's links
  // projected on the floor.
  double footprint_margin = 0.0;
};

std::string report_json(const sim::Scenario& scenario, std::span<const ReportRun> runs,
                        const ReportOptions& options);

}  // namespace rmpc::report
