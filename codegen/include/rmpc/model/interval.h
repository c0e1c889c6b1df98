// Interval: a closed range [lower, upper], the shape of every joint and rate bound.
#pragma once

namespace rmpc::model {

struct Interval {
  double lower = 0.0;
  double upper = 0.0;
  bool contains(double v) const { return lower <= v && v <= upper; }
  double clamp(double v) const { return v < lower ? lower : (v > upper ? upper : v); }
  double width() const { return upper - lower; }
};

}  // namespace rmpc::model
