// RunEvent: one fault event of a closed-loop run: a fault the scenario injected, what a
// controller's guard found, or a stop or fallback with its cause. A run's events are written
// beside its CSV (run_events_csv.h).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace rmpc::sim {

enum class RunEventKind {
  // Injected ([faults]).
  kDropout,  // a dropout begins (object -1: of all objects)
  kMissed,   // a detection missed
  kInvalid,  // a NaN or infinite position reported
  kOutlier,  // a position far off reported
  kFrozen,   // a frozen report begins
  kLate,     // the frame is later than delay_max (object -1)
  // What the controller made of them.
  kRejected,   // a measurement refused; cause: control::guard_event_name
  kPredicted,  // an object predicted instead of measured
  kStop,       // a stop begins (object -1); cause: control::stop_cause_name
  kFallback,   // a solve not used (object -1); cause: control::fallback_cause_name
  // The safety monitor (safety::SafetyMonitor).
  kIntervention,  // a command slowed or replaced by a stop (cause "slowed", "stopped"); object:
                  // the one whose reachable set decided
  // The task (control::StationWatch).
  kBlocked,    // an object keeps the arm from a station (cause "pick", "place"): the object
  kUnblocked,  // the arm goes on to that station (the object that blocked it)
};

// "dropout", "missed", "invalid", "outlier", "frozen", "late", "rejected", "predicted", "stop",
// "fallback", "intervention", "blocked", "unblocked"; and the kind of a name (nullopt for any
// other).
std::string_view run_event_name(RunEventKind k);
std::optional<RunEventKind> run_event_from_name(std::string_view name);
// The causes an event of kind k may carry (empty: none, written "-").
std::span<const std::string_view> run_event_causes(RunEventKind k);

struct RunEvent {
  double t = 0.0;   // the sample's time (s)
  int object = -1;  // the object's id, -1 for all or none
  RunEventKind kind = RunEventKind::kDropout;
  std::string_view cause;  // one of run_event_causes(kind), or empty
};

}  // namespace rmpc::sim
