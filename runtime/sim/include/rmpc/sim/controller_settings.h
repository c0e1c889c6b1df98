// The controllers' settings a scenario asks for, in one place for every command that runs one.
#pragma once

#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_parameters.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// The defaults of control::RmpcSettings with the scenario's links' radius, its [solver] budget,
// its [guard], its injected solver faults ([faults.solver]) and its [prediction] of the objects.
control::RmpcSettings rmpc_settings(const Scenario& scenario);

// The scenario's [ssm] radii and gains, with its [prediction] of the objects.
control::SsmParameters ssm_parameters(const Scenario& scenario);

}  // namespace rmpc::sim
