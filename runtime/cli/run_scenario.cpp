#include "run_scenario.h"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <utility>

#include "rmpc/builder/package_builder.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/simulator.h"

namespace rmpc::cli {

sim::RunResult run_scenario(std::string_view controller, const sim::Scenario& sc) {
  control::NominalTrajectory trajectory(sc.arm, sc.task);
  if (controller == "ssm") {
    control::SsmController ssm(sc.arm, std::move(trajectory), sc.ssm);
    return sim::Simulator(sc).run(ssm);
  }
  if (controller != "rmpc")
    throw std::invalid_argument(fmt::format("unknown controller '{}'", controller));
  // The package outlives the controller that calls into it.
  builder::PackageBuildOptions build;
  build.formulation = nlp::Formulation::kWholeArmRmpc;
  const builder::BuiltPackage package = builder::build_package(sc.arm, build);
  control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  control::RmpcController rmpc(sc.arm, std::move(trajectory), package.library.package(), settings);
  return sim::Simulator(sc).run(rmpc);
}

}  // namespace rmpc::cli
