// Simulator: the closed loop of a scenario at the arm's sample time dt. Each sample: the sensor
// measures the truth, the scenario's faults (if any, FaultInjector) corrupt the measurement, the
// controller returns rates u, which are applied as they are (never clamped; a rate outside its
// bounds is counted as a violation) at one place in the loop, the state advances exactly by
// x += dt u (the rates are held over the sample, so Euler is exact) or, with a modelled plant
// ([faults.plant], Plant), by the actuator's dynamics at the substeps, and the whole-arm
// clearance to every present object is checked at `substeps` + 1 points of the interval (both
// ends), the arm moving linearly in joint space (or by the plant) and the objects along their
// lines. Each contact is classed from the true states (CollisionEvent: unavoidable, or else with
// the arm moving or standing), and every fault event (injected, found by the controller's guard,
// a stop or fallback with its cause) is recorded in RunResult::events. The run stops when the
// controller reports the task done, or at max_time.
#pragma once

#include "rmpc/control/controller.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::sim {

class Simulator {
 public:
  explicit Simulator(Scenario scenario);

  // From the scenario's initial joints x0 (task.home), or from given ones. Each run starts the
  // sensor afresh from its seed, so runs of the same controller are identical. Throws
  // std::invalid_argument before any work when the run would exceed the limits of
  // run_limit_excess (scenario.h).
  RunResult run(control::Controller& controller) const;
  RunResult run(control::Controller& controller, const model::Joints<double>& x0) const;

  // The scenario as simulated: its objects already moving at [faults] speed_factor
  // (moving_objects), the factor then 1.
  const Scenario& scenario() const { return scenario_; }

 private:
  Scenario scenario_;
};

}  // namespace rmpc::sim
