// A run read with the scenario it was made with: the objects of its seed, and what must agree.
#pragma once

#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

// The scenario a run was made with: `scenario` itself, or with its drawn objects and sensor
// errors drawn again from the run's seed (a run of rmpc simulate --seed S).
Scenario scenario_of_run(const Scenario& scenario, const RunResult& run);
// Throws std::invalid_argument saying what differs between a run and the scenario it is to be
// read with: the scenario's name, the arm (by fingerprint), the sample time, the links' radius,
// the number of objects, the seed of drawn objects; or that the run has no samples. The message
// starts with "<run.file>: " for a run read from a file.
void check_run_matches(const Scenario& scenario, const RunResult& run);

}  // namespace rmpc::sim
