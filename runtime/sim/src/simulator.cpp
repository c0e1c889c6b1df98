#include "rmpc/sim/simulator.h"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/control/arm_envelope.h"
#include "rmpc/safety/safety_monitor.h"
#include "rmpc/sim/arm_clearance.h"
#include "rmpc/sim/fault_injector.h"
#include "rmpc/sim/motion_paths.h"
#include "rmpc/sim/plant.h"
#include "rmpc/sim/sensor_model.h"
#include "rmpc/sim/summary_statistics.h"

namespace rmpc::sim {
namespace {

constexpr double kBoundTolerance = 1e-9;  // rounding is not a violation
// A modelled plant whose joint rates are all below this stands still (rad/s).
constexpr double kStandingRate = 1e-3;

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

  void update(std::size_t i, int id, double t, double clearance, bool arm_stopped,
              bool unavoidable) {
    if (clearance > 0.0) {
      in_contact[i] = 0;
      return;
    }
    if (!in_contact[i]) {
      in_contact[i] = 1;
      episode[i] = events->size();
      events->push_back(CollisionEvent{id, t, t, clearance, arm_stopped, unavoidable});
      return;
    }
    CollisionEvent& e = (*events)[episode[i]];
    e.t_end = t;
    e.deepest = std::min(e.deepest, clearance);
  }
};

// What the controller made of the sample, as events: the guard's findings, a stop as it begins
// (or changes cause), a fallback.
void record_reactions(double t, const control::Command& cmd, const Sample* previous,
                      std::vector<RunEvent>& events) {
  for (const control::GuardEvent& g : cmd.guard_events) {
    if (g.kind == control::GuardEventKind::kPredicted)
      events.push_back(RunEvent{t, g.object, RunEventKind::kPredicted, {}});
    else
      events.push_back(
          RunEvent{t, g.object, RunEventKind::kRejected, control::guard_event_name(g.kind)});
  }
  const bool stopped = cmd.mode == control::Mode::kStopped;
  const bool began = !previous || previous->mode != control::Mode::kStopped ||
                     previous->stop_cause != cmd.stop_cause;
  if (stopped && began && cmd.stop_cause != control::StopCause::kNone)
    events.push_back(
        RunEvent{t, -1, RunEventKind::kStop, control::stop_cause_name(cmd.stop_cause)});
  if (cmd.fallback)
    events.push_back(
        RunEvent{t, -1, RunEventKind::kFallback, control::fallback_cause_name(cmd.cause)});
}

// A station an object keeps the arm from, as the controller's report of it begins and ends.
void record_blockage(double t, const std::optional<control::Blockage>& now,
                     std::optional<control::Blockage>& before, std::vector<RunEvent>& events) {
  const auto same = [](const control::Blockage& a, const control::Blockage& b) {
    return a.object == b.object && a.station == b.station && a.since == b.since;
  };
  const auto station = [](RunEventKind kind, const control::Blockage& b) {
    return run_event_causes(kind)[b.station == control::Phase::kPick ? 0 : 1];
  };
  if (before && (!now || !same(*before, *now)))
    events.push_back(RunEvent{t, before->object, RunEventKind::kUnblocked,
                              station(RunEventKind::kUnblocked, *before)});
  if (now && (!before || !same(*before, *now)))
    events.push_back(
        RunEvent{t, now->object, RunEventKind::kBlocked, station(RunEventKind::kBlocked, *now)});
  before = now;
}

// The controllers' predicted discs waiting for their stage's sample, checked against the truth
// there (a reactive object's future is known only then).
class PredictionCheck {
 public:
  // Checks the discs due at sample k (time t) against the objects' positions then.
  void at(std::size_t k, double t, std::span<const Cylinder> objects, RunSummary& sum) {
    while (!due_.empty() && due_.top().sample <= k) {
      const Pending p = due_.top();
      due_.pop();
      if (p.sample < k || p.disc.id < 0 || static_cast<std::size_t>(p.disc.id) >= objects.size())
        continue;
      const Cylinder& c = objects[static_cast<std::size_t>(p.disc.id)];
      if (!c.present(t)) continue;
      ++sum.predictions_checked;
      const double off = (c.position(t) - p.disc.centre).norm();
      if (off > p.disc.radius + kMissTolerance * (1.0 + p.disc.radius)) ++sum.prediction_misses;
    }
  }
  void add(std::size_t k, std::span<const control::PredictedDisc> discs) {
    for (const control::PredictedDisc& d : discs)
      if (d.stage >= 0) due_.push(Pending{k + static_cast<std::size_t>(d.stage), d});
  }

 private:
  // Rounding in the prediction is not a miss.
  static constexpr double kMissTolerance = 1e-9;
  struct Pending {
    std::size_t sample;
    control::PredictedDisc disc;
    bool operator>(const Pending& o) const { return sample > o.sample; }
  };
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> due_;
};

}  // namespace

Simulator::Simulator(Scenario scenario) : scenario_(std::move(scenario)) {
  // The truth moves at [faults] speed_factor; held as 1 after, so that scenario() is what runs.
  scenario_.objects = moving_objects(scenario_);
  scenario_.faults.speed_factor = 1.0;
}

RunResult Simulator::run(control::Controller& controller) const {
  return run(controller, scenario_.x0);
}

RunResult Simulator::run(control::Controller& controller, const model::Joints<double>& x0) const {
  const Scenario& s = scenario_;
  const double dt = s.arm.dt;
  const std::size_t n = s.objects.size();
  // The truth of this run: a reactive object's path grows as it reacts to the arm.
  std::vector<Cylinder> objects = s.objects;
  bool any_reactive = false;
  for (const Cylinder& c : objects) any_reactive = any_reactive || c.reactive();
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
  std::optional<FaultInjector> faults;
  if (s.faults.any) faults.emplace(s.faults, s.sensor.seed, n, dt);
  std::optional<Plant> plant;
  if (s.faults.plant.actuator != model::ActuatorModel::kZeroOrderHold)
    plant.emplace(s.faults.plant, x0);
  const ArmClearance arm(s.arm.links, s.link_radius);
  std::optional<safety::SafetyMonitor> monitor;
  if (s.monitor) monitor.emplace(s.arm.links, s.link_radius, dt, s.detection_radius, *s.monitor);
  control::Measurement m;
  m.objects.reserve(n);
  ContactTracker contacts{std::vector<char>(n, 0), std::vector<std::size_t>(n, 0), &r.collisions};
  // For telling unavoidable contacts (CollisionEvent::unavoidable): the column about the base the
  // arm cannot leave, and when each object could first be seen.
  const double column = control::arm_envelope(s.arm).retract_radius + s.link_radius;
  std::vector<double> first_seen(n, kInf);
  const auto unavoidable = [&](std::size_t i, double ts) {
    const Cylinder& c = objects[i];
    return c.position(ts).norm() - c.radius <= column ||
           !(ts - first_seen[i] > s.sensor.delay_max + dt);
  };

  PredictionCheck predictions;
  std::optional<control::Blockage> blocked;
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

    if (any_reactive) {
      const model::ArmPoints<double> pose = model::arm_points(s.arm.links, x);
      for (Cylinder& c : objects)
        if (c.reactive() && c.present(t)) step_reaction(c, t, dt, pose);
    }
    const double extra_delay = faults ? faults->extra_delay(t, r.events) : 0.0;
    sensor.measure(t, x, objects, m, extra_delay);
    predictions.at(k, t, objects, r.summary);
    if (faults) faults->apply(m, r.events);
    const control::Command cmd = controller.step(m);
    predictions.add(k, cmd.predictions);
    predictions.at(k, t, objects, r.summary);  // stage 0
    record_reactions(t, cmd, r.samples.empty() ? nullptr : &r.samples.back(), r.events);
    record_blockage(t, cmd.blocked, blocked, r.events);
    // The one place where the controller's command reaches the arm: through the monitor, if any,
    // which sees what the controller saw.
    model::Joints<double> u = cmd.u;
    if (monitor) {
      const safety::MonitorVerdict v = monitor->check(m, cmd.u);
      u = v.u;
      if (v.intervened)
        r.events.push_back(
            RunEvent{t, v.object, RunEventKind::kIntervention,
                     run_event_causes(RunEventKind::kIntervention)[v.scale > 0.0 ? 0 : 1]});
    }
    if (!within(s.arm.rate_bounds, u)) ++r.summary.rate_bound_violations;

    Sample& sample = r.samples.emplace_back();
    sample.t = t;
    sample.x = x;
    sample.u = u;
    sample.mode = cmd.mode;
    sample.fallback = cmd.fallback;
    sample.cause = cmd.cause;
    sample.stop_cause = cmd.stop_cause;
    sample.solved = cmd.solved;
    sample.solve_ms = cmd.solve_ms;
    sample.solve_cpu_ms = cmd.solve_cpu_ms;
    sample.iterations = cmd.iterations;
    sample.p4 = model::end_effector(s.arm.links, x);
    if (!cmd.plan.empty()) r.plans.push_back(PlanRecord{k, {cmd.plan.begin(), cmd.plan.end()}});
    for (std::size_t i = 0; i < n; ++i) {
      const Cylinder& c = objects[i];
      r.objects.push_back(ObjectState{c.position(t), c.height, c.present(t)});
      if (std::isinf(first_seen[i]) && c.present(t) && c.position(t).norm() <= s.detection_radius)
        first_seen[i] = t;
    }

    // The interval [t, t + dt] at substeps + 1 points: exact where it matters, i.e. below the
    // smallest clearance found so far in the interval, and for deciding contact. The ideal arm
    // moves linearly in joint space; a modelled plant by its own dynamics.
    double sample_min = kInf;
    const double h_step = dt / static_cast<double>(s.substeps);
    for (int j = 0; j <= s.substeps; ++j) {
      const double h = dt * static_cast<double>(j) / static_cast<double>(s.substeps);
      const double ts = t + h;
      if (plant && j > 0) plant->advance(u, h_step);
      const model::Joints<double> q = plant ? plant->joints() : model::Joints<double>(x + h * u);
      const bool standing = u.isZero() && (!plant || plant->rates_below(kStandingRate));
      const model::ArmPoints<double> p = model::arm_points(s.arm.links, q);
      for (std::size_t i = 0; i < n; ++i) {
        const Cylinder& c = objects[i];
        if (!c.present(ts)) {
          contacts.in_contact[i] = 0;
          continue;
        }
        const double cutoff = std::max(sample_min, std::numeric_limits<double>::min());
        const double cl = arm.clearance(p, c.position(ts), c.radius, c.height, cutoff);
        sample_min = std::min(sample_min, cl);
        if (cl <= 0.0)
          contacts.update(i, c.id, ts, cl, standing, unavoidable(i, ts));
        else
          contacts.in_contact[i] = 0;
      }
    }
    sample.clearance = sample_min;
    r.summary.min_clearance = std::min(r.summary.min_clearance, sample_min);

    x = plant ? plant->joints() : model::euler_step(x, u, dt);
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
    ++(e.unavoidable   ? sum.unavoidable_contacts
       : e.arm_stopped ? sum.struck_while_stopped
                       : sum.collisions);
  sum.wall_time = wall;
  sum.real_time_factor = wall > 0.0 ? t / wall : kInf;
  fill_sample_statistics(r, model::end_effector(s.arm.links, x), dt);
  return r;
}

}  // namespace rmpc::sim
