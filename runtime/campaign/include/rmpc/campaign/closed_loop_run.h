// closed_loop_run: one closed-loop run of a scenario with a named controller ("rmpc" or "ssm"),
// the controller made afresh with the scenario's settings (sim::rmpc_settings, its guard). Every
// command and every campaign run goes through it, so a replay of a campaign's run gives its figures
// bit for bit.
#pragma once

#include <string_view>

#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/solver/solver_package.h"

namespace rmpc::campaign {

// rmpc_package: the whole-arm-rmpc package for the scenario's arm (rmpc::builder), needed for
// "rmpc" only; it must outlive the call. Throws std::invalid_argument for an unknown controller.
sim::RunResult closed_loop_run(std::string_view controller, const sim::Scenario& scenario,
                               const solver::SolverPackage* rmpc_package);

}  // namespace rmpc::campaign
