#include "rmpc/sim/simulator.h"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/sim/arm_clearance.h"
#include "rmpc/sim/sensor_model.h"
#include "rmpc/sim/summary_statistics.h"

namespace rmpc::sim {
namespace {

constexpr double kBoundTolerance = 1e-9;  // rounding is not a violation

bool within(const config::JointBounds& b, const model::Joints<double>& v) {
  const auto bounds = b.as_array();
  for (std::size_t i = 0; i < 4; ++i) {
    const double x = v[static_cast<Eigen::Index>(i)];
    if (!(x >= bounds[i].lower - kBoundTolerance && x <= bounds[i].upper + kBoundTolerance))
      return false;
  }
  return true;
}

// Per object: whether the latest check was in contact, and then the episode it belongs to.
struct ContactTracker {
  std::vector<char> in_contact;
  std::vector<std::size_t> episode;
  std::vector<CollisionEvent>* events;

  void update(std::size_t i, int id, double t, double clearance, bool arm_stopped) {
    if (clearance > 0.0) {
      in_contact[i] = 0;
      return;
    }
    if (!in_contact[i]) {
      in_contact[i] = 1;
      episode[i] = events->size();
      events->push_back(CollisionEvent{id, t, t, clearance, arm_stopped});
      return;
    }
    CollisionEvent& e = (*events)[episode[i]];
    e.t_end = t;
    e.deepest = std::min(e.deepest, clearance);
  }
};

}  // namespace

Simulator::Simulator(Scenario scenario) : scenario_(std::move(scenario)) {}

RunResult Simulator::run(control::Controller& controller) const {
  return run(controller, scenario_.x0);
}

RunResult Simulator::run(control::Controller& controller, const model::Joints<double>& x0) const {
  const Scenario& s = scenario_;
  const double dt = s.arm.dt;
  const std::size_t n = s.objects.size();
  // The loader refuses such scenarios; one built in code is refused here, before any work.
  if (const auto excess = run_limit_excess(s))
    throw std::invalid_argument(fmt::format("Simulator: scenario '{}': {}", s.name, *excess));
  const auto max_samples = static_cast<std::size_t>(sim::max_samples(s));
  constexpr double kInf = std::numeric_limits<double>::infinity();

  RunResult r;
  r.controller = std::string(controller.name());
  r.scenario = s.name;
  r.arm = s.arm.name;
  r.arm_fingerprint = config::arm_fingerprint(s.arm);
  r.dt = dt;
  r.link_radius = s.link_radius;
  r.object_count = n;
  r.seed = s.random.seed;
  r.samples.reserve(max_samples);
  r.objects.reserve(max_samples * n);
  r.collisions.reserve(4 * n);
  r.summary.min_clearance = kInf;

  SensorModel sensor(s);
  const ArmClearance arm(s.arm.links, s.link_radius);
  control::Measurement m;
  m.objects.reserve(n);
  ContactTracker contacts{std::vector<char>(n, 0), std::vector<std::size_t>(n, 0), &r.collisions};

  model::Joints<double> x = x0;
  double t = 0.0;
  bool done = false;
  const auto wall_start = std::chrono::steady_clock::now();
  for (std::size_t k = 0;; ++k) {
    t = static_cast<double>(k) * dt;
    if (!within(s.arm.joint_bounds, x)) ++r.summary.joint_bound_violations;
    if (controller.task_done()) {
      done = true;
      break;
    }
    if (k >= max_samples) break;

    sensor.measure(t, x, s.objects, m);
    const control::Command cmd = controller.step(m);
    if (!within(s.arm.rate_bounds, cmd.u)) ++r.summary.rate_bound_violations;

    Sample& sample = r.samples.emplace_back();
    sample.t = t;
    sample.x = x;
    sample.u = cmd.u;
    sample.mode = cmd.mode;
    sample.fallback = cmd.fallback;
    sample.cause = cmd.cause;
    sample.solved = cmd.solved;
    sample.solve_ms = cmd.solve_ms;
    sample.iterations = cmd.iterations;
    sample.p4 = model::end_effector(s.arm.links, x);
    if (!cmd.plan.empty()) r.plans.push_back(PlanRecord{k, {cmd.plan.begin(), cmd.plan.end()}});
    for (const Cylinder& c : s.objects)
      r.objects.push_back(ObjectState{c.position(t), c.height, c.present(t)});

    // The interval [t, t + dt] at substeps + 1 points: exact where it matters, i.e. below the
    // smallest clearance found so far in the interval, and for deciding contact.
    double sample_min = kInf;
    for (int j = 0; j <= s.substeps; ++j) {
      const double h = dt * static_cast<double>(j) / static_cast<double>(s.substeps);
      const double ts = t + h;
      const model::ArmPoints<double> p =
          model::arm_points(s.arm.links, model::Joints<double>(x + h * cmd.u));
      for (std::size_t i = 0; i < n; ++i) {
        const Cylinder& c = s.objects[i];
        if (!c.present(ts)) {
          contacts.in_contact[i] = 0;
          continue;
        }
        const double cutoff = std::max(sample_min, std::numeric_limits<double>::min());
        const double cl = arm.clearance(p, c.position(ts), c.radius, c.height, cutoff);
        sample_min = std::min(sample_min, cl);
        contacts.update(i, c.id, ts, cl, cmd.u.isZero());
      }
    }
    sample.clearance = sample_min;
    r.summary.min_clearance = std::min(r.summary.min_clearance, sample_min);

    x = model::euler_step(x, cmd.u, dt);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  r.t_final = t;
  r.x_final = x;
  RunSummary& sum = r.summary;
  sum.task_done = done;
  sum.completion_time = done ? t : std::numeric_limits<double>::quiet_NaN();
  sum.cycles_done = controller.cycles_done();
  sum.simulated_time = t;
  for (const CollisionEvent& e : r.collisions)
    ++(e.arm_stopped ? sum.struck_while_stopped : sum.collisions);
  sum.wall_time = wall;
  sum.real_time_factor = wall > 0.0 ? t / wall : kInf;
  fill_sample_statistics(r, model::end_effector(s.arm.links, x), dt);
  return r;
}

}  // namespace rmpc::sim
