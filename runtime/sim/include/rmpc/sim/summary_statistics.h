// The parts of a RunSummary computed from the recorded samples once a run is over.
#pragma once

#include <span>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

// Fills samples, time_stopped, time_rmpc, the solve-time figures, fallbacks, rms_jerk and
// vertical_reversals of r.summary from r.samples and r.x_final's P4 (given as p4_final).
// The counts of r.events too (count_events), and the outcome (fill_outcome).
void fill_sample_statistics(RunResult& r, const Eigen::Vector3d& p4_final, double dt);

// faults_injected, measurements_rejected, predictions and monitor_interventions of s from a run's
// events.
void count_events(std::span<const RunEvent> events, RunSummary& s);

// blocks and time_blocked of r.summary from r.events and r.t_final, and why a run not done is not
// (unfinished, unless already given): blocked at a station still at the end (its last kBlocked
// event without a kUnblocked), else a protective stop the run ended in, else time ran out.
void fill_outcome(RunResult& r);

}  // namespace rmpc::sim
