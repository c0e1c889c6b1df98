// Summary tables: a RunSummary as an aligned two-column table (figure, value), and two summaries
// side by side for comparing controllers on one scenario (figure, first, second).
#pragma once

#include <cstdio>
#include <string_view>

#include "rmpc/sim/run_summary.h"

namespace rmpc::sim {

void print_summary(std::FILE* out, const RunSummary& s, std::string_view name);
void print_summary_pair(std::FILE* out, const RunSummary& a, std::string_view name_a,
                        const RunSummary& b, std::string_view name_b);

}  // namespace rmpc::sim
