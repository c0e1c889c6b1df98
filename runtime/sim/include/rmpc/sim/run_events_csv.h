// A run's fault events (RunResult::events) as CSV beside its run CSV: run.csv -> run.events.csv,
// with the header t,object,event,cause and one row per event: t the sample's time, object an id
// of the run's objects or -1 (all, or none), event a name of run_event_name, cause one of
// run_event_causes(event) or "-" for an event without one.
#pragma once

#include <filesystem>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

std::filesystem::path events_csv_path(const std::filesystem::path& run_csv);

// Creates or replaces the file; throws std::runtime_error naming it when it cannot be written.
void write_events_csv(const std::filesystem::path& path, const RunResult& r);

// Reads the events of a run read back by read_run_csv into r.events, and counts them into
// r.summary (faults_injected, measurements_rejected, predictions, monitor_interventions; blocks,
// time_blocked and unfinished by fill_outcome). Throws
// std::runtime_error naming the file and line, as read_run_csv does, on a bad header, a t that is
// not one of r's samples or goes back in time, an object outside [-1, object_count), an unknown
// event or a cause it cannot carry, a row of another length or a last line cut.
void read_events_csv(const std::filesystem::path& path, RunResult& r);

}  // namespace rmpc::sim
