// Interval: a closed range [lower, upper] of a bounded quantity, e.g. one joint angle or rate.
#pragma once

namespace rmpc::config {

struct Interval {
  double lower = 0.0;
  double upper = 0.0;

  bool contains(double v) const { return lower <= v && v <= upper; }
};

}  // namespace rmpc::config
