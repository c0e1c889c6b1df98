// Blockage: an object keeping the arm from a station of the task (the pick or the place), as a
// controller reports it (Command::blocked, StationWatch).
#pragma once

#include "rmpc/control/phase.h"

namespace rmpc::control {

struct Blockage {
  int object = -1;                // the object's id
  Phase station = Phase::kPlace;  // Phase::kPick or Phase::kPlace
  double since = 0.0;             // the sample it was found blocked at (s)
  bool on_station = false;        // the object's disc (ClockHolder) covers the station
};

}  // namespace rmpc::control
