// The parts of a RunSummary computed from the recorded samples once a run is over.
#pragma once

#include <span>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

// Fills samples, time_stopped, time_rmpc, the solve-time figures, fallbacks, rms_jerk and
// vertical_reversals of r.summary from r.samples and r.x_final's P4 (given as p4_final).
// The counts of r.events too (count_events).
void fill_sample_statistics(RunResult& r, const Eigen::Vector3d& p4_final, double dt);

// faults_injected, measurements_rejected, predictions and monitor_interventions of s from a run's
// events.
void count_events(std::span<const RunEvent> events, RunSummary& s);

}  // namespace rmpc::sim
