// ArmConfig: everything that defines one arm and its controller, read from a TOML file (the
// format is examples/arms/default-arm.toml, the default arm of the reference problem). Every key
// is required and checked; nothing is defaulted.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "rmpc/config/joint_bounds.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/disturbance_set.h"
#include "rmpc/model/feasible_set.h"
#include "rmpc/model/rmpc_options.h"

namespace rmpc::config {

// The ranges are those of config::limits (plausible_range.h), checked by the loader with the
// semantic checks noted here.
struct ArmConfig {
  // Letters, digits, '_' and '-', starting with a letter or '_' (not "__" or '_' and a capital),
  // at most limits::kMaxNameLength characters: it becomes the C prefix of the solver package.
  std::string name;

  model::LinkLengths links;  // L1, L2, L3 (m), each in kLength
  JointBounds joint_bounds;  // alpha, beta, gamma, theta (rad), lower <= upper, in kAngle
  // alpha', beta', gamma', theta' (rad/s), lower <= 0 <= upper (the arm can stand still), in
  // kRate
  JointBounds rate_bounds;
  // |d/dt alpha'|, ... |d/dt theta'| (rad/s^2), each in kAcceleration: the rate changes the
  // nominal trajectory may ask of each joint. The NLP does not use them (its model changes rates
  // at once), so they leave the solver package's code unchanged.
  std::array<double, 4> acceleration_bounds{};

  double r_arm = 0.0;  // reach radius R_arm (m), in kLength
  double z_min = 0.0;  // floor (m), < z_max, in kCoordinate
  double z_max = 0.0;  // ceiling (m), in kCoordinate

  double delta_v = 0.0;  // velocity disturbance bound (m/s), in kSpeed
  double delta_z = 0.0;  // height disturbance bound (m), in kNonNegativeLength

  double dt = 0.0;                  // sample time (s), in kSampleTime
  int horizon = 0;                  // N, in [1, kMaxHorizon]
  std::array<double, 4> weights{};  // c1..c4 (weights[0] is c1), each in kWeight
  double slack_max = 0.0;           // eps_max, the slack bound 0 <= eps_k <= eps_max, in kWeight
  double progress_weight = 0.0;     // w_theta, on (theta_{k+1} - theta_ref)^2, in kWeight

  // Radial displacement bound from the velocity disturbance over one sample (m).
  double delta_r() const { return delta_v * dt; }
  // The tightened reach radius R_eff = R_arm - delta_r (m); the loader checks it is > 0.
  double reach_tightened() const { return r_arm - delta_r(); }

  // The same numbers as the model's sets: X of eq. (19) with U, and W of eq. (20).
  model::FeasibleSet feasible_set() const {
    return {joint_bounds.as_array(), rate_bounds.as_array(), r_arm, z_min, z_max};
  }
  model::DisturbanceSet disturbance_set() const { return {delta_v, delta_z}; }
  // The generator's options for this arm at horizon N (Euler dynamics).
  model::RmpcOptions rmpc_options(int n) const {
    model::RmpcOptions o;
    o.links = links;
    o.feasible = feasible_set();
    o.dt = dt;
    o.horizon = n;
    o.weights = weights;
    o.slack_max = slack_max;
    o.progress_weight = progress_weight;
    return o;
  }
};

// Reads and checks an arm file. Throws ConfigError (naming the file, line and key) when the file
// cannot be read, is not TOML, misses a key, has an unknown key, a value of the wrong type, a
// value outside its plausible range (given in the message) or values that contradict each other
// (floor not below ceiling, a rate bound excluding 0, a tightened reach radius <= 0).
ArmConfig load_arm_config(const std::filesystem::path& path);

// The same for TOML text already in memory; source_name stands for the file in errors.
ArmConfig parse_arm_config(std::string_view toml_text, std::string_view source_name);

}  // namespace rmpc::config
