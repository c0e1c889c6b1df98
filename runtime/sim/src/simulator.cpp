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

// One run of the closed loop: the truth, the sensor and the faults, the monitor, and what is
// recorded; run() takes the samples in order until the task is done or the run's limit.
class RunLoop {
 public:
  RunLoop(const Scenario& s, control::Controller& controller, const model::Joints<double>& x0)
      : s_(s),
        controller_(controller),
        dt_(s.arm.dt),
        n_(s.objects.size()),
        max_samples_(static_cast<std::size_t>(sim::max_samples(s))),
        objects_(s.objects),
        sensor_(s),
        arm_(s.arm.links, s.link_radius),
        contacts_{std::vector<char>(n_, 0), std::vector<std::size_t>(n_, 0), &r_.collisions},
        column_(control::arm_envelope(s.arm).retract_radius + s.link_radius),
        first_seen_(n_, kInf),
        x_(x0) {
    for (const Cylinder& c : objects_) any_reactive_ = any_reactive_ || c.reactive();
    if (s.faults.any) faults_.emplace(s.faults, s.sensor.seed, n_, dt_);
    if (s.faults.plant.actuator != model::ActuatorModel::kZeroOrderHold)
      plant_.emplace(s.faults.plant, x0);
    if (s.monitor)
      monitor_.emplace(s.arm.links, s.link_radius, dt_, s.detection_radius, *s.monitor);
    m_.objects.reserve(n_);
    start_result();
  }

  RunResult run() {
    const auto wall_start = std::chrono::steady_clock::now();
    for (std::size_t k = 0;; ++k) {
      t_ = static_cast<double>(k) * dt_;
      if (!within(s_.arm.joint_bounds, x_)) ++r_.summary.joint_bound_violations;
      check_floor();
      if (controller_.task_done()) {
        done_ = true;
        break;
      }
      if (k >= max_samples_) break;
      step(k);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    finish(wall);
    return std::move(r_);
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // The run's identity, and room for every sample.
  void start_result() {
    r_.controller = std::string(controller_.name());
    r_.scenario = s_.name;
    r_.arm = s_.arm.name;
    r_.arm_fingerprint = config::arm_fingerprint(s_.arm);
    r_.dt = dt_;
    r_.link_radius = s_.link_radius;
    r_.object_count = n_;
    r_.seed = s_.random.seed;
    r_.samples.reserve(max_samples_);
    r_.objects.reserve(max_samples_ * n_);
    r_.collisions.reserve(4 * n_);
    r_.summary.min_clearance = kInf;
    r_.summary.min_floor_height = kInf;
  }

  void check_floor() {
    const model::ArmPoints<double> p = model::arm_points(s_.arm.links, x_);
    const double height = std::min(p.p3.z(), p.p4.z()) - s_.arm.z_min;
    r_.summary.min_floor_height = std::min(r_.summary.min_floor_height, height);
    if (height < -kFloorTolerance) ++r_.summary.floor_violations;
  }

  // Sample k: the objects react, the controller commands, the command reaches the arm, and the
  // interval to the next sample is checked for contact.
  void step(std::size_t k) {
    if (any_reactive_) {
      const model::ArmPoints<double> pose = model::arm_points(s_.arm.links, x_);
      for (Cylinder& c : objects_)
        if (c.reactive() && c.present(t_)) step_reaction(c, t_, dt_, pose);
    }
    const control::Command cmd = command(k);
    const model::Joints<double> u = monitored(cmd);
    if (!within(s_.arm.rate_bounds, u)) ++r_.summary.rate_bound_violations;
    Sample& sample = record(k, cmd, u);
    sample.clearance = sweep(u);
    r_.summary.min_clearance = std::min(r_.summary.min_clearance, sample.clearance);
    x_ = plant_ ? plant_->joints() : model::euler_step(x_, u, dt_);
  }

  // The controller's command on this sample's measurement, with the predictions due checked and
  // what it reported recorded as events.
  control::Command command(std::size_t k) {
    const double extra_delay = faults_ ? faults_->extra_delay(t_, r_.events) : 0.0;
    sensor_.measure(t_, x_, objects_, m_, extra_delay);
    predictions_.at(k, t_, objects_, r_.summary);
    if (faults_) faults_->apply(m_, r_.events);
    control::Command cmd = controller_.step(m_);
    predictions_.add(k, cmd.predictions);
    predictions_.at(k, t_, objects_, r_.summary);  // stage 0
    record_reactions(t_, cmd, r_.samples.empty() ? nullptr : &r_.samples.back(), r_.events);
    record_blockage(t_, cmd.blocked, blocked_, r_.events);
    return cmd;
  }

  // The one place where the controller's command reaches the arm: through the monitor, if any,
  // which sees what the controller saw.
  model::Joints<double> monitored(const control::Command& cmd) {
    if (!monitor_) return cmd.u;
    const safety::MonitorVerdict v = monitor_->check(m_, cmd.u);
    if (v.intervened)
      r_.events.push_back(
          RunEvent{t_, v.object, RunEventKind::kIntervention,
                   run_event_causes(RunEventKind::kIntervention)[v.scale > 0.0 ? 0 : 1]});
    return v.u;
  }

  // The sample as commanded and applied, its plan, and the objects' states at it.
  Sample& record(std::size_t k, const control::Command& cmd, const model::Joints<double>& u) {
    Sample& sample = r_.samples.emplace_back();
    sample.t = t_;
    sample.x = x_;
    sample.u = u;
    sample.mode = cmd.mode;
    sample.fallback = cmd.fallback;
    sample.cause = cmd.cause;
    sample.stop_cause = cmd.stop_cause;
    sample.solved = cmd.solved;
    sample.solve_ms = cmd.solve_ms;
    sample.solve_cpu_ms = cmd.solve_cpu_ms;
    sample.iterations = cmd.iterations;
    sample.background = cmd.background;
    sample.p4 = model::end_effector(s_.arm.links, x_);
    if (!cmd.plan.empty()) r_.plans.push_back(PlanRecord{k, {cmd.plan.begin(), cmd.plan.end()}});
    for (std::size_t i = 0; i < n_; ++i) {
      const Cylinder& c = objects_[i];
      r_.objects.push_back(ObjectState{c.position(t_), c.height, c.present(t_)});
      if (std::isinf(first_seen_[i]) && c.present(t_) &&
          c.position(t_).norm() <= s_.detection_radius)
        first_seen_[i] = t_;
    }
    return sample;
  }

  // The interval [t, t + dt] at substeps + 1 points: exact where it matters, i.e. below the
  // smallest clearance found so far in the interval, and for deciding contact. The ideal arm
  // moves linearly in joint space; a modelled plant by its own dynamics. Returns the interval's
  // smallest clearance.
  double sweep(const model::Joints<double>& u) {
    double sample_min = kInf;
    const double h_step = dt_ / static_cast<double>(s_.substeps);
    for (int j = 0; j <= s_.substeps; ++j) {
      const double h = dt_ * static_cast<double>(j) / static_cast<double>(s_.substeps);
      const double ts = t_ + h;
      if (plant_ && j > 0) plant_->advance(u, h_step);
      const model::Joints<double> q = plant_ ? plant_->joints() : model::Joints<double>(x_ + h * u);
      const bool standing = u.isZero() && (!plant_ || plant_->rates_below(kStandingRate));
      const model::ArmPoints<double> p = model::arm_points(s_.arm.links, q);
      for (std::size_t i = 0; i < n_; ++i) {
        const Cylinder& c = objects_[i];
        if (!c.present(ts)) {
          contacts_.in_contact[i] = 0;
          continue;
        }
        const double cutoff = std::max(sample_min, std::numeric_limits<double>::min());
        const double cl = arm_.clearance(p, c.position(ts), c.radius, c.height, cutoff);
        sample_min = std::min(sample_min, cl);
        if (cl <= 0.0)
          contacts_.update(i, c.id, ts, cl, standing, unavoidable(i, ts));
        else
          contacts_.in_contact[i] = 0;
      }
    }
    return sample_min;
  }

  // A contact the arm could not have avoided (CollisionEvent::unavoidable): in the column about
  // the base the arm cannot leave, or before the object could be seen and reacted to.
  bool unavoidable(std::size_t i, double ts) const {
    const Cylinder& c = objects_[i];
    return c.position(ts).norm() - c.radius <= column_ ||
           !(ts - first_seen_[i] > s_.sensor.delay_max + dt_);
  }

  // The run's summary: how it ended, the contacts by kind, the time taken and the statistics
  // over the samples.
  void finish(double wall) {
    r_.t_final = t_;
    r_.x_final = x_;
    RunSummary& sum = r_.summary;
    sum.task_done = done_;
    sum.completion_time = done_ ? t_ : std::numeric_limits<double>::quiet_NaN();
    sum.cycles_done = controller_.cycles_done();
    sum.simulated_time = t_;
    for (const CollisionEvent& e : r_.collisions)
      ++(e.unavoidable   ? sum.unavoidable_contacts
         : e.arm_stopped ? sum.struck_while_stopped
                         : sum.collisions);
    sum.wall_time = wall;
    sum.real_time_factor = wall > 0.0 ? t_ / wall : kInf;
    fill_sample_statistics(r_, model::end_effector(s_.arm.links, x_), dt_);
  }

  const Scenario& s_;
  control::Controller& controller_;
  const double dt_;
  const std::size_t n_;
  const std::size_t max_samples_;
  // The truth of this run: a reactive object's path grows as it reacts to the arm.
  std::vector<Cylinder> objects_;
  bool any_reactive_ = false;
  SensorModel sensor_;
  std::optional<FaultInjector> faults_;
  std::optional<Plant> plant_;
  const ArmClearance arm_;
  std::optional<safety::SafetyMonitor> monitor_;
  control::Measurement m_;
  RunResult r_;
  ContactTracker contacts_;
  // For telling unavoidable contacts: the column about the base the arm cannot leave, and when
  // each object could first be seen.
  const double column_;
  std::vector<double> first_seen_;
  PredictionCheck predictions_;
  std::optional<control::Blockage> blocked_;
  model::Joints<double> x_;
  double t_ = 0.0;
  bool done_ = false;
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
  // The loader refuses such scenarios; one built in code is refused here, before any work.
  if (const auto excess = run_limit_excess(scenario_))
    throw std::invalid_argument(
        fmt::format("Simulator: scenario '{}': {}", scenario_.name, *excess));
  return RunLoop(scenario_, controller, x0).run();
}

}  // namespace rmpc::sim
