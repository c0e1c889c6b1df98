#include "rmpc/campaign/closed_loop_run.h"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/simulator.h"

namespace rmpc::campaign {

sim::RunResult closed_loop_run(std::string_view controller, const sim::Scenario& sc,
                               const solver::SolverPackage* rmpc_package) {
  control::NominalTrajectory trajectory(sc.arm, sc.task);
  if (controller == "ssm") {
    control::SsmController ssm(sc.arm, std::move(trajectory), sim::ssm_parameters(sc), {},
                               sc.guard);
    return sim::Simulator(sc).run(ssm);
  }
  if (controller != "rmpc")
    throw std::invalid_argument(fmt::format("unknown controller '{}'", controller));
  if (rmpc_package == nullptr)
    throw std::invalid_argument("closed_loop_run: the rmpc controller needs its solver package");
  // The scenario's settings: by default the iteration budget, so the run does not depend on the
  // machine.
  control::RmpcController rmpc(sc.arm, std::move(trajectory), *rmpc_package,
                               sim::rmpc_settings(sc));
  return sim::Simulator(sc).run(rmpc);
}

}  // namespace rmpc::campaign
