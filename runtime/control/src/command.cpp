#include "rmpc/control/command.h"

namespace rmpc::control {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kNominal:
      return "nominal";
    case Mode::kRmpc:
      return "rmpc";
    case Mode::kRejoin:
      return "rejoin";
    case Mode::kSlowed:
      return "slowed";
    case Mode::kStopped:
      return "stopped";
  }
  return "unknown";
}

const char* fallback_cause_name(FallbackCause c) {
  switch (c) {
    case FallbackCause::kNone:
      return "none";
    case FallbackCause::kSolveFailed:
      return "solve failed";
    case FallbackCause::kOverTime:
      return "over time budget";
    case FallbackCause::kOverIterations:
      return "over iteration budget";
    case FallbackCause::kInjected:
      return "injected";
    case FallbackCause::kInjectedSlow:
      return "injected over budget";
  }
  return "unknown";
}

const char* stop_cause_name(StopCause c) {
  switch (c) {
    case StopCause::kNone:
      return "none";
    case StopCause::kObjectAtBase:
      return "object at base";
    case StopCause::kCriticalRegion:
      return "critical region";
    case StopCause::kObjectLost:
      return "object lost";
    case StopCause::kNeverValid:
      return "no valid measurement";
  }
  return "unknown";
}

const char* guard_event_name(GuardEventKind k) {
  switch (k) {
    case GuardEventKind::kNonFinite:
      return "non-finite";
    case GuardEventKind::kTooOld:
      return "too old";
    case GuardEventKind::kImpossibleJump:
      return "impossible jump";
    case GuardEventKind::kStale:
      return "stale";
    case GuardEventKind::kPredicted:
      return "predicted";
  }
  return "unknown";
}

std::optional<Mode> mode_from_name(std::string_view name) {
  for (Mode m : {Mode::kNominal, Mode::kRmpc, Mode::kRejoin, Mode::kSlowed, Mode::kStopped})
    if (name == mode_name(m)) return m;
  return std::nullopt;
}

}  // namespace rmpc::control
