// RobustInvariantSet: the set Z of eqs. (22)-(23), the states from which the arm can still get
// clear of the worst object the disturbance set allows, computed for the arm's kinematic model
// x+ = x + dt u, u in U. The nominal trajectory should stay inside it, so that a switch to the
// RMPC at any point finds a feasible escape.
//
// What is computed, and under which assumptions:
//  - The arm's joints are measured exactly (Measurement); the disturbance W of eq. (20) acts on
//    the objects only: the measured speed may be low by delta_v and the height by delta_z.
//  - Worst case: an object of the maximum height h_max (a parameter: the tallest object of the
//    scenario) appears at the detection circle's edge and heads straight for the arm at the
//    maximum speed v_max + delta_v, speeding up at the objects' acceleration bound a_max. Its
//    surface reaches the arm's footprint, the reach disc of radius R_arm, after the T that
//    solves (v_max + delta_v) T + a_max T^2 / 2 = R_detect - R_arm - r_object (the reach of
//    the RMPC's predictions; T = (R_detect - R_arm - r_object) / (v_max + delta_v) for
//    a_max = 0, the paper's case), i.e. n = min(floor(T / dt), N_p) samples (N_p, the arm's
//    horizon, bounds what the RMPC plans).
//  - By then the arm must be safe, at the same base rotation theta (the object may come from
//    any side, so turning away is not counted on), in X (P4 within R_arm, above z_min and below
//    z_max, the joints within their bounds), one of two ways:
//     - lifted: P4, and by default the elbow P3, at least at z_req = max(z_min, h_max + delta_z +
//       clearance), with P4's signed horizontal radius rho at least its present one (pulling in
//       under the object is not counted on);
//     - retracted, when the parameters give a retract radius R_r > 0: P2, P3 and P4 within R_r
//       of the base's axis. R_r is what objects passing the base no closer than a known distance
//       leave free (their paths' least miss distance less their radius, the links' radius and a
//       margin); it protects from objects too tall to fly over as well, and not from one that
//       walks into the base (the protective stop's case).
//  - The rates are boxes and the model is an integrator per joint, so a safe configuration y
//    is reachable in exactly max_i ceil(|y_i - x_i| / (dt |rate bound of i on that side|))
//    samples, and steps_to_safety(x) is the least such count over the safe set. It is found by
//    bisection on the count: for n samples, a grid of `grid` points per joint over the joints
//    reachable in n samples (theta fixed) is searched for a safe configuration. Every
//    configuration found is truly safe and reachable, so the count is an upper bound on the
//    exact one: the computed Z is an inner approximation of Z (it may miss states, never admits
//    one it should not).
//  - Z_k = { x in X : steps_to_safety(x) <= n - k }, k = 0 .. N_p - 1: from Z_k the arm is safe
//    within the n - k samples left after k of them have passed; Z = Z_0.
// P2 is not constrained: L1 rises from the base, which no lifting clears, so an object that
// comes that close is beyond what Z can promise (the paper's RMPC constrains P4 alone).
#pragma once

#include <optional>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {

struct RobustInvariantSetParameters {
  double detection_radius = 8.0;     // objects are measured from this distance on (m)
  double object_height = 2.0;        // h_max, the tallest object's measured height (m)
  double object_speed = 1.5;         // v_max, the fastest measured speed (m/s); delta_v is added
  double object_acceleration = 0.0;  // a_max, the objects' acceleration bound (m/s^2)
  double object_radius = 0.4;        // the largest object's radius (m)
  double clearance = 0.0;       // extra height over h_max + delta_z, e.g. the links' radius (m)
  bool lift_elbow = true;       // P3 must clear the height too, not only P4
  double retract_radius = 0.0;  // R_r: the arm inside it is safe too (m); 0: lifting only
  int grid = 25;                // points per joint of the search, in [2, 65]
};

class RobustInvariantSet {
 public:
  using Joints = model::Joints<double>;

  // Throws std::invalid_argument for negative distances, speeds or heights or a grid out of
  // range.
  RobustInvariantSet(const config::ArmConfig& arm, const RobustInvariantSetParameters& params);

  const RobustInvariantSetParameters& parameters() const { return params_; }
  double warning_time() const { return warning_time_; }             // T (s), >= 0
  int available_steps() const { return available_steps_; }          // n = min(floor(T / dt), N_p)
  double required_height() const { return required_height_; }       // z_req (m)
  double retract_radius() const { return params_.retract_radius; }  // R_r (m), 0: not counted

  // x in X: the joint bounds, the reach disc and floor and ceiling at P4.
  bool in_feasible_set(const Joints& x) const;
  // The least number of samples to a safe (lifted or retracted) configuration from x (within
  // the joint bounds); 0 when x is safe, nullopt when no safe configuration exists at x's theta.
  std::optional<int> steps_to_safety(const Joints& x) const;
  // A safe configuration reachable from x in steps_to_safety(x) samples (x itself when it is
  // safe), the target of an escape; nullopt as above.
  std::optional<Joints> safe_configuration(const Joints& x) const;
  // x in Z_k, k >= 0: x in X and steps_to_safety(x) <= available_steps() - k.
  bool contains(const Joints& x, int k = 0) const;
  // The first phase time (a sample) at which the trajectory is outside Z, nullopt if none. The
  // cycles repeat the same samples, so the first cycle decides.
  std::optional<double> first_exit(const NominalTrajectory& trajectory) const;

 private:
  // Is a safe configuration within n samples of x? It is written to *witness if so.
  bool safe_within(const Joints& x, int n, Joints* witness = nullptr) const;
  struct Escape {
    int steps;
    Joints target;
  };
  std::optional<Escape> escape(const Joints& x) const;

  config::ArmConfig arm_;
  RobustInvariantSetParameters params_;
  double warning_time_ = 0.0;
  int available_steps_ = 0;
  double required_height_ = 0.0;
};

}  // namespace rmpc::control
