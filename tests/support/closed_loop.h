// closed_loop: one closed-loop run of a scenario with the default arm's whole-arm package, as
// `rmpc simulate` runs it (the scenario's settings for either controller). For the tests that
// link rmpc::default_arm_whole_n20.
#pragma once

#include <string>
#include <utility>

#include "default_arm_whole_n20.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"

namespace rmpc_test {

// controller: "ssm" for the baseline, anything else for the RMPC.
inline rmpc::sim::RunResult closed_loop(const std::string& controller,
                                        const rmpc::sim::Scenario& sc) {
  rmpc::control::NominalTrajectory trajectory(sc.arm, sc.task);
  if (controller == "ssm") {
    rmpc::control::SsmController ssm(sc.arm, std::move(trajectory), rmpc::sim::ssm_parameters(sc),
                                     {}, sc.guard);
    return rmpc::sim::Simulator(sc).run(ssm);
  }
  rmpc::control::RmpcController rmpc(sc.arm, std::move(trajectory),
                                     RMPC_SOLVER_PACKAGE(default_arm_whole_n20_),
                                     rmpc::sim::rmpc_settings(sc));
  return rmpc::sim::Simulator(sc).run(rmpc);
}

}  // namespace rmpc_test
