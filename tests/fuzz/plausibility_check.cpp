#include "plausibility_check.h"

#include <cmath>
#include <sstream>

#include "fuzz_driver.h"
#include "rmpc/sim/run_cell_ranges.h"

namespace rmpc::fuzz {
namespace {

namespace limits = config::limits;

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

void PlausibilityCheck::fail(std::string_view key, const std::string& value,
                             const std::string& allowed) const {
  throw FuzzFailure("accepted " + what_ + ": " + std::string(key) + " = " + value + ", allowed " +
                    allowed);
}

void PlausibilityCheck::in(std::string_view key, double v,
                           const config::PlausibleRange& range) const {
  if (!range.contains(v)) fail(key, number(v), range.describe());
}

void PlausibilityCheck::at_most(std::string_view key, double v, double most) const {
  if (!(v <= most)) fail(key, number(v), "at most " + number(most));
}

void PlausibilityCheck::finite(std::string_view key, double v) const {
  if (!std::isfinite(v)) fail(key, number(v), "a finite number");
}

void PlausibilityCheck::arm(const config::ArmConfig& a) {
  const PlausibilityCheck c("an arm");
  for (double l : {a.links.l1, a.links.l2, a.links.l3})
    c.in("arm.link_lengths", l, limits::kLength);
  for (const auto& b : a.joint_bounds.as_array()) {
    c.in("arm.joint_bounds", b.lower, limits::kAngle);
    c.in("arm.joint_bounds", b.upper, limits::kAngle);
  }
  for (const auto& b : a.rate_bounds.as_array()) {
    c.in("arm.rate_bounds", b.lower, limits::kRate);
    c.in("arm.rate_bounds", b.upper, limits::kRate);
    if (!(b.lower <= 0.0 && b.upper >= 0.0))
      c.fail("arm.rate_bounds", "[" + number(b.lower) + ", " + number(b.upper) + "]",
             "bounds that contain 0 (the arm must be able to stand still)");
  }
  for (double acc : a.acceleration_bounds)
    c.in("arm.acceleration_bounds", acc, limits::kAcceleration);
  c.in("workspace.reach_radius", a.r_arm, limits::kLength);
  c.in("workspace.floor", a.z_min, limits::kCoordinate);
  c.in("workspace.ceiling", a.z_max, limits::kCoordinate);
  c.in("disturbance.delta_v", a.delta_v, limits::kSpeed);
  c.in("disturbance.delta_z", a.delta_z, limits::kNonNegativeLength);
  c.in("controller.sample_time", a.dt, limits::kSampleTime);
  c.at_most("controller.horizon", a.horizon, limits::kMaxHorizon);
  for (double w : a.weights) c.in("controller.weights", w, limits::kWeight);
  c.in("controller.slack_max", a.slack_max, limits::kWeight);
  c.in("controller.progress_weight", a.progress_weight, limits::kWeight);
}

void PlausibilityCheck::scenario(const sim::Scenario& s) {
  arm(s.arm);
  const PlausibilityCheck c("a scenario");
  for (const Eigen::Vector3d& p : {s.task.home, s.task.pick, s.task.place})
    for (double x : p) c.in("task point", x, limits::kCoordinate);
  c.in("task.approach_height", s.task.approach_height, limits::kLength);
  c.in("task.dwell", s.task.dwell, limits::kDuration);
  c.at_most("task.cycles", s.task.cycles, limits::kMaxCycles);
  c.in("detection.radius", s.detection_radius, limits::kLength);
  c.at_most("objects", static_cast<double>(s.objects.size()), limits::kMaxObjects);
  c.at_most("random.count", s.random.count, limits::kMaxObjects);
  for (double v : {s.random.speed_min, s.random.speed_max}) c.in("random.speed", v, limits::kSpeed);
  for (double v :
       {s.random.radius_min, s.random.radius_max, s.random.height_min, s.random.height_max})
    c.in("random.radius/height", v, limits::kLength);
  for (double v : {s.random.start_min, s.random.start_max})
    c.in("random.start", v, limits::kDuration);
  for (double v : {s.random.miss_min, s.random.miss_max})
    c.in("random.miss_distance", v, limits::kNonNegativeLength);
  for (const sim::Cylinder& o : s.objects) {
    for (double x : o.p0) c.in("objects.position", x, limits::kCoordinate);
    for (double v : o.v) c.in("objects.velocity", v, limits::kVelocity);
    c.in("objects.radius", o.radius, limits::kLength);
    c.in("objects.height", o.height, limits::kLength);
    c.in("objects.start", o.t_start, limits::kDuration);
    if (o.path.empty()) continue;
    c.in("objects.motion.top_speed", o.top_speed, limits::kSpeed);
    c.in("objects.motion.top_acceleration", o.top_acceleration, limits::kObjectAcceleration);
    c.at_most("objects.motion segments", static_cast<double>(o.path.size()),
              static_cast<double>(limits::kMaxPathSegments));
  }
  c.in("sensor.delay_min", s.sensor.delay_min, limits::kDuration);
  c.in("sensor.delay_max", s.sensor.delay_max, limits::kDuration);
  c.in("sensor.error_scale", s.sensor.error_scale, limits::kFraction);
  c.in("safety.link_radius", s.link_radius, limits::kLength);
  for (double r : {s.ssm.r2, s.ssm.r3}) c.in("ssm.r2/r3", r, limits::kLength);
  c.in("simulation.max_time", s.max_time, limits::kDuration);
  c.at_most("simulation.substeps", s.substeps, limits::kMaxSubsteps);
  c.at_most("samples x substeps", s.max_time / s.arm.dt * s.substeps,
            static_cast<double>(limits::kMaxSubstepsPerRun));
  faults(c, s);
}

void PlausibilityCheck::faults(const PlausibilityCheck& c, const sim::Scenario& s) {
  const sim::FaultSettings& f = s.faults;
  c.in("faults.error_factor", f.error_factor, limits::kErrorFactor);
  c.in("faults.position_noise", f.position_noise, limits::kNonNegativeLength);
  for (double rate :
       {f.dropout.rate, f.missed_rate, f.invalid_rate, f.outlier.rate, f.frozen.rate, f.late.rate})
    c.in("faults rate", rate, limits::kFraction);
  for (double t : f.dropout.times) c.in("faults.dropout.times", t, limits::kDuration);
  c.at_most("faults.dropout.object", f.dropout.object, static_cast<double>(s.objects.size()) - 1);
  c.in("faults.outlier.distance", f.outlier.distance, limits::kLength);
  c.in("faults.late.extra", f.late.extra, limits::kDuration);
  c.in("faults.plant.tau", f.plant.parameters.tau, limits::kActuatorTimeConstant);
  c.in("faults.plant.omega", f.plant.parameters.omega, limits::kNaturalFrequency);
  c.in("faults.plant.zeta", f.plant.parameters.zeta, limits::kDampingRatio);
  c.in("faults.plant.accel_max", f.plant.parameters.accel_max, limits::kAcceleration);
  c.in("faults.plant.joint_noise", f.plant.joint_noise, limits::kJointNoise);
  if (!s.guard) return;
  c.in("guard.max_speed", s.guard->max_speed, limits::kSpeed);
  for (double t : {s.guard->max_age, s.guard->predict_limit})
    c.in("guard time", t, limits::kDuration);
  c.in("guard.position_tolerance", s.guard->position_tolerance, limits::kNonNegativeLength);
  c.in("solver.milliseconds", s.solve.milliseconds, limits::kSolveBudgetMs);
}

void PlausibilityCheck::run(const sim::RunResult& r) {
  PlausibilityCheck c("a run");
  if (r.controller != "rmpc" && r.controller != "ssm")
    c.fail("controller", "'" + r.controller + "'", "rmpc or ssm");
  c.in("dt", r.dt, limits::kSampleTime);
  c.in("link_radius", r.link_radius, limits::kLength);
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const sim::Sample& s = r.samples[k];
    c.what_ = "a run (sample " + std::to_string(k) + ")";
    c.in("t", s.t, limits::kDuration);
    if (k > 0 && !(s.t > r.samples[k - 1].t))
      c.fail("t", number(s.t), "after the previous sample's " + number(r.samples[k - 1].t));
    for (double v : s.x) c.in("joint", v, limits::kAngle);
    for (double v : s.u) c.in("joint rate", v, limits::kRate);
    for (double v : s.p4) c.in("p4", v, limits::kCoordinate);
    c.finite("solve_ms", s.solve_ms);
    if (s.iterations < 0) c.fail("iterations", std::to_string(s.iterations), ">= 0");
    if (std::isnan(s.clearance)) c.fail("clearance", "nan", "a number or inf");
  }
  c.what_ = "a run";
  for (const sim::ObjectState& o : r.objects) {
    for (double x : o.position) c.in("object position", x, sim::kObjectCoordinate);
    c.in("object height", o.height, limits::kLength);
  }
}

}  // namespace rmpc::fuzz
