// The 200 instances of the reference problem paper-rmpc (docs/reference-problem.md):
// parameter vectors x0, theta_ref, z_req_0..z_req_{N-1}, R_eff, made from the spec's
// deterministic sequence r(i, j) = ((7919 i + 104729 j) mod 1000) / 1000.
#pragma once

#include <vector>

namespace rmpc_test {

struct ReferenceInstanceSettings {
  int horizon = 20;
  double floor = 0.2;    // z_min, where no object is
  double delta_z = 0.1;  // added to the object's height
  double r_eff = 4.97;   // R_arm - delta_r
};

inline constexpr int kReferenceInstances = 200;

// Throws std::out_of_range for i outside 0 .. 199 and std::invalid_argument for a horizon below 1.
std::vector<double> reference_instance(int i, const ReferenceInstanceSettings& settings = {});

// Step t of the receding-horizon sequence that starts at instance i: the arm has moved to x0
// (4 values, usually the first planned state of step t - 1) and the object's window of stages
// has moved t stages earlier. Step 0 with x0 of instance i is the instance itself.
std::vector<double> receding_horizon_step(int i, int t, const std::vector<double>& x0,
                                          const ReferenceInstanceSettings& settings = {});

}  // namespace rmpc_test
