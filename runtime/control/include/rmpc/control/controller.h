// Controller: the interface every controller of the closed loop implements, so the RMPC and the
// speed-and-separation baseline run in the same simulator and the same tests. A third
// controller is a new file, not an edit of the loop. Once a controller has made its first
// solves, step() allocates nothing outside Ipopt (whose solves allocate their iterates) while the
// objects' ids stay below kGuardCapacity: the Command's spans point into the controller's
// buffers, sized at construction (checked with LimitMalloc in the controllers' tests).
#pragma once

#include <string_view>

#include "rmpc/control/command.h"
#include "rmpc/control/measurement.h"

namespace rmpc::control {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  // One sample: the measurement at time t -> the rates to hold until the next sample.
  virtual Command step(const Measurement& m) = 0;
  // Pick-and-place cycles completed so far, and whether the whole task is done.
  virtual int cycles_done() const = 0;
  virtual bool task_done() const = 0;
};

}  // namespace rmpc::control
