#include "rmpc/sim/controller_settings.h"

namespace rmpc::sim {

control::RmpcSettings rmpc_settings(const Scenario& s) {
  control::RmpcSettings settings;
  settings.link_radius = s.link_radius;
  settings.track_objects = s.track_objects;
  settings.budget = s.solve.budget;
  settings.solve_budget_iterations = s.solve.iterations;
  settings.solve_budget_ms = s.solve.milliseconds;
  settings.guard = s.guard;
  settings.inject_failure_every = s.faults.solver.fail_every;
  settings.inject_slow_every = s.faults.solver.slow_every;
  return settings;
}

control::SsmParameters ssm_parameters(const Scenario& s) {
  control::SsmParameters p = s.ssm;
  p.track_objects = s.track_objects;
  return p;
}

}  // namespace rmpc::sim
