#include "rmpc/validate/run_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmpc/sim/arm_clearance.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_matches.h"
#include "validation_text.h"

namespace rmpc::validate {
namespace {

// "<file>: " for a run read from a file, as the readers' messages start.
std::string where(const sim::RunResult& run) {
  return run.file.empty() ? std::string() : run.file.string() + ": ";
}

// The run's states and commands drive CVODE, which given a NaN fails with a message about its
// step size: they are refused first, with the sample's time (read_run_csv refuses them in a
// file; this is for a run made in the process).
void check_finite(const sim::RunResult& run) {
  for (const sim::Sample& s : run.samples)
    if (!std::isfinite(s.t) || !s.x.allFinite() || !s.u.allFinite())
      throw std::invalid_argument(
          fmt::format("{}the sample at t = {} s has a {} that is not finite: the run cannot be "
                      "replayed",
                      where(run), s.t, !s.u.allFinite() ? "command" : "state or time"));
}

// A reactive object's path is the run's (it reacted to the arm), rebuilt from its recorded
// positions: from its first sample on, each sample is a constant acceleration (as the simulator
// moves it), so v(k+1) = 2 (p(k+1) - p(k)) / dt - v(k), starting from its walk; over the last
// sample, which has no later record, it keeps its velocity. The others are left as they are.
std::vector<sim::Cylinder> moved_objects(const sim::Scenario& sc, const sim::RunResult& run) {
  std::vector<sim::Cylinder> out = sim::moving_objects(sc);
  const double dt = run.dt;
  for (std::size_t i = 0; i < out.size(); ++i) {
    sim::Cylinder& c = out[i];
    if (!c.reactive()) continue;
    Eigen::Vector2d v = c.reaction.walk;
    for (std::size_t k = 0; k < run.samples.size(); ++k) {
      if (!run.object(k, i).present) continue;
      const Eigen::Vector2d p = run.object(k, i).position;
      const double t = run.samples[k].t;
      Eigen::Vector2d a = Eigen::Vector2d::Zero();
      if (k + 1 < run.samples.size() && run.object(k + 1, i).present) {
        const Eigen::Vector2d v_next = 2.0 * (run.object(k + 1, i).position - p) / dt - v;
        a = (v_next - v) / dt;
      }
      c.path.push_back(sim::MotionSegment{t, p, v, a});
      v += dt * a;
    }
  }
  return out;
}

// The report's settings, its clearances at +inf until a sample lowers them.
ValidationReport start_report(const sim::RunResult& run, const ValidationOptions& o) {
  ValidationReport r;
  r.actuator = o.actuator;
  r.parameters = o.parameters;
  r.cvode = o.cvode;
  r.dt = run.dt;
  r.samples = static_cast<int>(run.samples.size());
  r.dense_points = o.dense_points;
  r.sampled_clearance = r.substep_clearance = r.continuous_clearance =
      std::numeric_limits<double>::infinity();
  return r;
}

// The replayed state x against the run's sample s: the largest joint and P4 errors so far.
void compare_sample(const sim::Scenario& sc, const State& x, const sim::Sample& s,
                    ValidationReport& r) {
  const Joints q = model::joints_of<double>(x);
  for (int j = 0; j < 4; ++j)
    r.joint_error[static_cast<std::size_t>(j)] =
        std::max(r.joint_error[static_cast<std::size_t>(j)], std::abs(q[j] - s.x[j]));
  const double e = (model::end_effector(sc.arm.links, q) - s.p4).norm();
  if (e > r.p4_error) {
    r.p4_error = e;
    r.p4_error_t = s.t;
  }
}

}  // namespace

ValidationReport validate_run(const sim::Scenario& sc, const sim::RunResult& run,
                              const ValidationOptions& o) {
  sim::check_run_matches(sc, run);
  check_finite(run);
  const ActuatorFunctions f(o.actuator, o.parameters);
  CvodeIntegrator cvode(f, o.cvode);
  const sim::ArmClearance arm(sc.arm.links, sc.link_radius);
  const double dt = run.dt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The links' points once per state; each object is searched only below the least so far (the
  // minimum stays exact: ArmClearance's cutoff). The objects as the simulator moved them: at
  // [faults] speed_factor, and a reactive one along the path the run recorded.
  const std::vector<sim::Cylinder> objects = moved_objects(sc, run);
  auto clearance_at = [&](double t, const model::ArmPoints<double>& pts) {
    double c = kInf;
    for (const sim::Cylinder& obj : objects) {
      if (obj.present(t))
        c = std::min(c, arm.clearance(pts, obj.position(t), obj.radius, obj.height, c));
    }
    return c;
  };

  ValidationReport r = start_report(run, o);
  ViolationTracker violations(XrConstraints::of(sc.arm));
  const std::size_t stride = std::max<std::size_t>(
      1, run.samples.size() / static_cast<std::size_t>(std::max(1, o.jacobian_points)));
  std::vector<State> jac_x;
  std::vector<Joints> jac_u;

  auto add_dense = [&](double t, const State& x) {
    const Joints q = model::joints_of<double>(x);
    const model::ArmPoints<double> pts = model::arm_points(sc.arm.links, q);
    DenseSample d{t, x, pts.p4, clearance_at(t, pts)};
    if (d.clearance < r.continuous_clearance) {
      r.continuous_clearance = d.clearance;
      r.continuous_clearance_t = t;
    }
    violations.dense(t, q, d.p4);
    r.dense.push_back(std::move(d));
  };

  r.dense.reserve(run.samples.size() * static_cast<std::size_t>(o.dense_points) + 1);
  State x = f.at_rest(run.samples.front().x);
  for (std::size_t k = 0; k < run.samples.size(); ++k) {
    const sim::Sample& s = run.samples[k];
    compare_sample(sc, x, s, r);
    r.sampled_clearance =
        std::min(r.sampled_clearance, clearance_at(s.t, model::arm_points(sc.arm.links, s.x)));
    r.substep_clearance = std::min(r.substep_clearance, s.clearance);
    violations.sample(s.t, s.x, s.p4);
    if (k == 0) add_dense(s.t, x);
    if (k % stride == 0) {
      jac_x.push_back(x);
      jac_u.push_back(s.u);
    }
    try {
      x = cvode.sample(x, s.u, dt, o.dense_points,
                       [&](double h, const State& xh) { add_dense(s.t + h, xh); });
    } catch (const std::runtime_error& failure) {
      throw std::runtime_error(
          fmt::format("{}the sample at t = {} s: {}", where(run), s.t, failure.what()));
    }
  }
  r.constraints = violations.result();
  r.jacobian = jacobian_check(f, cvode, jac_x, jac_u, dt);
  r.cvode_steps = cvode.steps();
  return r;
}

void print_validation(std::FILE* out, const ValidationReport& r) {
  fmt::print(out, "Continuous validation: {}\n", describe(r.actuator, r.parameters, r.cvode));
  fmt::print(out, "{} samples of {} s, {} dense points per sample, {} CVODE steps\n\n", r.samples,
             r.dt, r.dense_points, r.cvode_steps);
  fmt::print(out, "Euler prediction against CVODE at the samples\n");
  static const char* joints[4] = {"alpha", "beta", "gamma", "theta"};
  for (int j = 0; j < 4; ++j)
    fmt::print(out, "  {:<28} {:>10.3e} rad\n", fmt::format("max |error| {}", joints[j]),
               r.joint_error[static_cast<std::size_t>(j)]);
  fmt::print(out, "  {:<28} {:>10.3e} m    at t = {:.2f} s\n\n", "max |error| P4", r.p4_error,
             r.p4_error_t);
  fmt::print(out, "Minimum whole-arm clearance\n");
  fmt::print(out, "  {:<28} {:>10.4f} m\n", "at the samples (Euler)", r.sampled_clearance);
  fmt::print(out, "  {:<28} {:>10.4f} m\n", "simulator's sub-steps", r.substep_clearance);
  fmt::print(out, "  {:<28} {:>10.4f} m    at t = {:.2f} s\n\n", "continuous (CVODE)",
             r.continuous_clearance, r.continuous_clearance_t);
  fmt::print(out, "Constraints of X_r: depth of violation (rad or m; 0: satisfied)\n");
  fmt::print(out, "  {:<16} {:>13} {:>16} {:>12} {:>9} {:>17}\n", "constraint", "sampled depth",
             "continuous depth", "time out (s)", "episodes", "missed intervals");
  for (const ConstraintViolation& v : r.constraints)
    fmt::print(out, "  {:<16} {:>13.3e} {:>16.3e} {:>12.3f} {:>9} {:>17}\n", v.name,
               v.sampled_depth, v.continuous_depth, v.duration, v.episodes, v.missed_intervals);
  fmt::print(out,
             "\nJacobian of the discrete model against CVODES sensitivities over one sample "
             "({} points)\n",
             r.jacobian.points);
  fmt::print(out, "  {:<28} {:>10.3e}\n", "Euler: max relative error", r.jacobian.euler);
  fmt::print(out, "  {:<28} {:>10.3e}\n", "RK4: max relative error", r.jacobian.rk4);
}

void write_dense_csv(const std::filesystem::path& path, const ValidationReport& r) {
  // Owned, so that a print that throws does not leak it.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "w"), &std::fclose);
  std::FILE* out = file.get();
  if (!out) throw std::runtime_error("cannot write the dense trajectory '" + path.string() + "'");
  const int n = model::actuator_states(r.actuator);
  static const char* groups[3] = {"q", "r", "a"};
  fmt::print(out, "t");
  for (int i = 0; i < n; ++i) fmt::print(out, ",{}{}", groups[i / 4], i % 4);
  fmt::print(out, ",p4x,p4y,p4z,clearance\n");
  for (const DenseSample& d : r.dense) {
    fmt::print(out, "{}", d.t);
    for (int i = 0; i < n; ++i) fmt::print(out, ",{}", d.x[i]);
    fmt::print(out, ",{},{},{},{}\n", d.p4[0], d.p4[1], d.p4[2], d.clearance);
  }
  const bool failed = std::ferror(out) != 0;
  if (std::fclose(file.release()) != 0 || failed)
    throw std::runtime_error("cannot write the dense trajectory '" + path.string() + "'");
}

}  // namespace rmpc::validate
