// Order statistics of a sample of figures (solve times, completion-time ratios), as the summaries
// report them: the median, and percentiles by the nearest-rank method.
#pragma once

#include <vector>

namespace rmpc::sim {

// Both sort `values` in place; 0 for an empty sample.
double median(std::vector<double>& values);
double nearest_rank(std::vector<double>& values, double fraction);  // fraction in (0, 1]

}  // namespace rmpc::sim
