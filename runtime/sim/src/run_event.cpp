#include "rmpc/sim/run_event.h"

#include <array>

namespace rmpc::sim {
namespace {

constexpr std::array<std::string_view, 13> kNames = {
    "dropout",   "missed", "invalid",  "outlier",      "frozen",  "late",     "rejected",
    "predicted", "stop",   "fallback", "intervention", "blocked", "unblocked"};
// The names of control::guard_event_name (but "predicted", an event of its own),
// control::stop_cause_name and control::fallback_cause_name, but "none".
constexpr std::array<std::string_view, 4> kRejectedCauses = {"non-finite", "too old",
                                                             "impossible jump", "stale"};
constexpr std::array<std::string_view, 4> kStopCauses = {"object at base", "critical region",
                                                         "object lost", "no valid measurement"};
constexpr std::array<std::string_view, 2> kInterventionCauses = {"slowed", "stopped"};
// control::phase_name of the stations.
constexpr std::array<std::string_view, 2> kStations = {"pick", "place"};
constexpr std::array<std::string_view, 5> kFallbackCauses = {"solve failed", "over time budget",
                                                             "over iteration budget", "injected",
                                                             "injected over budget"};

}  // namespace

std::string_view run_event_name(RunEventKind k) {
  return kNames[static_cast<std::size_t>(k)];
}

std::optional<RunEventKind> run_event_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return static_cast<RunEventKind>(i);
  return std::nullopt;
}

std::span<const std::string_view> run_event_causes(RunEventKind k) {
  switch (k) {
    case RunEventKind::kRejected:
      return kRejectedCauses;
    case RunEventKind::kStop:
      return kStopCauses;
    case RunEventKind::kFallback:
      return kFallbackCauses;
    case RunEventKind::kIntervention:
      return kInterventionCauses;
    case RunEventKind::kBlocked:
    case RunEventKind::kUnblocked:
      return kStations;
    default:
      return {};
  }
}

}  // namespace rmpc::sim
