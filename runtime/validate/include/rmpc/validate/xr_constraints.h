// XrConstraints: the constraints of the tightened set X_r checked along a trajectory: the joint
// bounds (8), the tightened reach R_eff = R_arm - delta_r, the floor z_min and the ceiling z_max
// at P4. Each is a residual in its own unit (rad or m), > 0 when violated, so depths of different
// runs compare directly. The floors the RMPC raises over objects are not in a run's file; the
// objects are covered by the whole-arm clearance instead.
//
// ViolationTracker follows a trajectory through them: the residuals at the samples (what a
// sampled check sees) and at dense points between them (the continuous truth), giving for each
// constraint the deepest violation, the time spent outside, the number of episodes and the
// sample intervals that were violated although both of their ends were satisfied.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/model/interval.h"
#include "rmpc/model/tightened_set.h"

namespace rmpc::validate {

struct XrConstraints {
  static constexpr int kCount = 11;
  static constexpr double kTolerance = 1e-9;  // residuals up to this count as satisfied
  std::array<model::Interval, 4> joints;
  model::TightenedSet set;  // X (-) W': R_eff, z_min, z_max (the floors over objects are not here)

  static XrConstraints of(const config::ArmConfig& arm);
  static const char* name(int i);  // "alpha >= lower", ..., "reach", "floor", "ceiling"
  std::array<double, kCount> residuals(const model::Joints<double>& q,
                                       const Eigen::Vector3d& p4) const;
};

struct ConstraintViolation {
  std::string name;
  double sampled_depth = 0.0;     // the largest residual at the samples, 0 if none is positive
  double continuous_depth = 0.0;  // the largest residual at any dense point
  double duration = 0.0;          // time with residual > 0 (s), crossings interpolated
  int episodes = 0;               // separate stretches outside
  int missed_intervals = 0;       // violated between two samples that both satisfy it
};

class ViolationTracker {
 public:
  explicit ViolationTracker(const XrConstraints& constraints);

  // A sample's state (the sampled check), and the dense points after it up to the next sample
  // (time-ordered; the first call to dense() after sample() continues from that sample).
  void sample(double t, const model::Joints<double>& q, const Eigen::Vector3d& p4);
  void dense(double t, const model::Joints<double>& q, const Eigen::Vector3d& p4);

  std::vector<ConstraintViolation> result() const;
  // The deepest continuous violation over all constraints (0 if none), and its index.
  double worst_depth(int* which = nullptr) const;

 private:
  void close_interval(const std::array<double, XrConstraints::kCount>& end);
  XrConstraints c_;
  std::array<ConstraintViolation, XrConstraints::kCount> v_{};
  std::array<double, XrConstraints::kCount> last_{}, sample_start_{}, interval_max_{};
  double last_t_ = 0.0;
  bool started_ = false;
};

}  // namespace rmpc::validate
