// GuardEvent: what a controller's MeasurementGuard found about one object at one sample: a
// measurement it refused (and why), or that it predicted the object instead of measuring it.
#pragma once

namespace rmpc::control {

enum class GuardEventKind {
  kNonFinite,       // a position, velocity, height or age that is NaN or infinite
  kTooOld,          // older than GuardSettings::max_age
  kImpossibleJump,  // farther from the last valid one than max_speed allows
  kStale,           // the previous report repeated bit for bit (a frozen sensor)
  kPredicted,       // not measured validly: predicted from its last valid measurement
};

// "non-finite", "too old", "impossible jump", "stale", "predicted".
const char* guard_event_name(GuardEventKind k);

struct GuardEvent {
  int object = 0;  // its id
  GuardEventKind kind = GuardEventKind::kPredicted;
};

}  // namespace rmpc::control
