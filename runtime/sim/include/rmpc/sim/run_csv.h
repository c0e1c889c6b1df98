// The time series of a RunResult as CSV: a header, then one row per sample,
//   t, alpha, beta, gamma, theta, u_alpha, u_beta, u_gamma, u_theta, mode, fallback, solve_ms,
//   iterations, p4x, p4y, p4z, clearance, then obj<i>_x, obj<i>_y, obj<i>_h, obj<i>_present
// for each object i of the scenario (i = its id). mode is its name (nominal, rmpc, rejoin,
// slowed, stopped), fallback and obj<i>_present are 0 or 1, clearance is inf when no object is
// present; numbers are written in the shortest form that reads back exactly.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include "rmpc/sim/run_result.h"

namespace rmpc::sim {

// The header line (without the newline) for `object_count` objects.
std::string run_csv_header(std::size_t object_count);

// Writes the CSV to an open stream, or to a file (created or replaced); throws
// std::runtime_error naming the file when it cannot be written.
void write_run_csv(std::FILE* out, const RunResult& r);
void write_run_csv(const std::filesystem::path& path, const RunResult& r);

}  // namespace rmpc::sim
