#include "rmpc/report/report_json.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "json_writer.h"
#include "rmpc/control/arm_footprint.h"
#include "rmpc/control/command.h"
#include "rmpc/model/tightened_set.h"
#include "rmpc/sim/arm_clearance.h"

namespace rmpc::report {
namespace {

using Eigen::Vector3d;

// The paper's tightened floor z_min + w_z at a sample, from the truth: an object's height plus
// delta_z where its disc, grown by the link radius and the margin, touches the arm's links
// projected on the floor (the arm is over it); z_min elsewhere.
double tightened_floor(const sim::RunResult& r, std::size_t k, const sim::Scenario& sc,
                       const model::ArmPoints<double>& p, const model::TightenedSet& xr,
                       double margin) {
  double floor = xr.floor;
  for (std::size_t i = 0; i < r.object_count; ++i) {
    const sim::ObjectState& o = r.object(k, i);
    if (!o.present) continue;
    const double reach = sc.objects[i].radius + r.link_radius + margin;
    if (control::footprint_distance(p, o.position).distance <= reach)
      floor = std::max(floor, xr.floor_over(o.height));
  }
  return floor;
}

struct Approach {
  std::size_t object = 0, sample = 0;
  double clearance = std::numeric_limits<double>::infinity();
};

void write_bounds(JsonWriter& w, std::string_view name, const config::JointBounds& b) {
  w.key(name);
  w.begin_array();
  for (const model::Interval& i : b.as_array()) {
    w.begin_array();
    w.number(i.lower);
    w.number(i.upper);
    w.end_array();
  }
  w.end_array();
}

void write_summary(JsonWriter& w, const sim::RunSummary& s) {
  w.key("summary");
  w.begin_object();
  w.field("task_done", s.task_done);
  w.field("unfinished", s.unfinished);
  w.field("completion_time", s.completion_time);
  w.field("cycles_done", s.cycles_done);
  w.field("simulated_time", s.simulated_time);
  w.field("samples", s.samples);
  w.field("min_clearance", s.min_clearance);
  w.field("collisions", s.collisions);
  w.field("struck_while_stopped", s.struck_while_stopped);
  w.field("time_stopped", s.time_stopped);
  w.field("time_rmpc", s.time_rmpc);
  w.field("solves", s.solves);
  w.field("solve_ms_median", s.solve_ms_median);
  w.field("solve_ms_p99", s.solve_ms_p99);
  w.field("solve_ms_max", s.solve_ms_max);
  w.field("fallbacks", s.fallbacks);
  w.field("rms_jerk", s.rms_jerk);
  w.field("vertical_reversals", s.vertical_reversals);
  w.field("unavoidable_contacts", s.unavoidable_contacts);
  w.field("stops", s.stops);
  w.field("faults_injected", s.faults_injected);
  w.field("measurements_rejected", s.measurements_rejected);
  w.field("predictions", s.predictions);
  w.field("blocks", s.blocks);
  w.field("time_blocked", s.time_blocked);
  w.end_object();
}

// The fault events, column by column: the sample's time, the object (-1: all or none), the
// kind's name and its cause (empty for none).
void write_events(JsonWriter& w, const std::vector<sim::RunEvent>& events) {
  w.key("events");
  w.begin_object();
  w.key("t");
  w.array_of(events, [](const sim::RunEvent& e) { return e.t; });
  w.key("object");
  w.array_of(events, [](const sim::RunEvent& e) { return e.object; });
  w.key("kind");
  w.begin_array();
  for (const sim::RunEvent& e : events) w.string(sim::run_event_name(e.kind));
  w.end_array();
  w.key("cause");
  w.begin_array();
  for (const sim::RunEvent& e : events) w.string(e.cause);
  w.end_array();
  w.end_object();
}

// The samples' time series: time, mode, fallbacks, solves, state and input.
void write_samples(JsonWriter& w, const std::vector<sim::Sample>& samples) {
  w.key("t");
  w.array_of(samples, [](const sim::Sample& s) { return s.t; });
  w.key("mode");
  w.begin_array();
  for (const sim::Sample& s : samples) w.string(control::mode_name(s.mode));
  w.end_array();
  w.key("fallback");
  w.array_of(samples, [](const sim::Sample& s) { return s.fallback ? 1.0 : 0.0; });
  w.key("solve_ms");  // null where no optimisation ran
  w.array_of(samples, [](const sim::Sample& s) { return s.solved ? s.solve_ms : std::nan(""); });
  w.key("iterations");
  w.array_of(samples, [](const sim::Sample& s) { return s.iterations; });
  for (const auto& [name, input] : {std::pair{"x", false}, std::pair{"u", true}}) {
    const bool of_u = input;  // a copy: clang before 16 cannot capture a binding
    w.key(name);
    w.begin_array();
    for (Eigen::Index j = 0; j < 4; ++j)
      w.array_of(samples, [&](const sim::Sample& s) { return (of_u ? s.u : s.x)[j]; });
    w.end_array();
  }
}

// P2, P3 and P4 at every sample, coordinate by coordinate.
void write_arm_points(JsonWriter& w, const std::vector<model::ArmPoints<double>>& points) {
  for (const auto& [name, point] : {std::pair{"p2", &model::ArmPoints<double>::p2},
                                    std::pair{"p3", &model::ArmPoints<double>::p3},
                                    std::pair{"p4", &model::ArmPoints<double>::p4}}) {
    const auto member = point;  // captured below, as of_u is
    w.key(name);
    w.begin_array();
    for (Eigen::Index c = 0; c < 3; ++c)
      w.array_of(points, [&](const model::ArmPoints<double>& p) { return (p.*member)[c]; });
    w.end_array();
  }
}

// The validator's continuous trajectory, when the run has one.
void write_dense(JsonWriter& w, const ReportRun& rr) {
  if (rr.dense_file.empty()) return;
  w.key("dense");
  w.begin_object();
  w.field("file", rr.dense_file.string());
  w.key("t");
  w.array_of(rr.dense_t, [](double v) { return v; });
  w.key("p4z");
  w.array_of(rr.dense_p4z, [](double v) { return v; });
  w.key("clearance");
  w.array_of(rr.dense_clearance, [](double v) { return v; });
  w.end_object();
}

// Each object's track, column by column, and its closest approach: its clearance to the whole
// arm at every sample it is present (infinite when it never is).
std::vector<Approach> write_objects(JsonWriter& w, const sim::RunResult& r, const sim::Scenario& sc,
                                    const std::vector<model::ArmPoints<double>>& points) {
  const std::size_t n = r.samples.size();
  const sim::ArmClearance arm(sc.arm.links, r.link_radius);
  std::vector<Approach> closest(r.object_count);
  w.key("objects");
  w.begin_array();
  for (std::size_t i = 0; i < r.object_count; ++i) {
    closest[i].object = i;
    w.begin_object();
    w.field("id", sc.objects[i].id);
    w.field("radius", sc.objects[i].radius);
    const auto col = [&](auto get) {
      w.begin_array();
      for (std::size_t k = 0; k < n; ++k) w.number(get(r.object(k, i)));
      w.end_array();
    };
    w.key("x");
    col([](const sim::ObjectState& o) { return o.position.x(); });
    w.key("y");
    col([](const sim::ObjectState& o) { return o.position.y(); });
    w.key("h");
    col([](const sim::ObjectState& o) { return o.height; });
    w.key("present");
    col([](const sim::ObjectState& o) { return o.present ? 1.0 : 0.0; });
    w.end_object();
    for (std::size_t k = 0; k < n; ++k) {
      const sim::ObjectState& o = r.object(k, i);
      if (!o.present) continue;
      const double c = arm.clearance(points[k], o.position, sc.objects[i].radius, o.height);
      if (c < closest[i].clearance) closest[i] = Approach{i, k, c};
    }
  }
  w.end_array();
  return closest;
}

// The closest approaches of the objects that were present, by time.
void write_closest(JsonWriter& w, const sim::RunResult& r, const std::vector<Approach>& closest) {
  w.key("closest");
  w.begin_array();
  for (const Approach& a : closest) {
    w.begin_object();
    w.field("object", static_cast<double>(a.object));
    w.field("sample", static_cast<double>(a.sample));
    w.field("t", r.samples[a.sample].t);
    w.field("clearance", a.clearance);
    w.end_object();
  }
  w.end_array();
}

// The samples of the side and top views: the options' instants, else the closest approaches.
void write_instants(JsonWriter& w, const sim::RunResult& r, const std::vector<Approach>& closest,
                    const ReportOptions& options) {
  const std::size_t n = r.samples.size();
  w.key("instants");
  w.begin_array();
  if (options.instants.empty())
    for (const Approach& a : closest) w.number(static_cast<double>(a.sample));
  for (double t : options.instants)
    w.number(std::clamp(std::round(t / r.dt), 0.0, static_cast<double>(n - 1)));
  w.end_array();
}

// The plans: sample index and the planned P4 path ([x, y, z] per step).
void write_plans(JsonWriter& w, const std::vector<sim::PlanRecord>& plans) {
  w.key("plans");
  w.begin_object();
  w.key("sample");
  w.array_of(plans, [](const sim::PlanRecord& p) { return static_cast<double>(p.sample); });
  w.key("p4");
  w.begin_array();
  for (const sim::PlanRecord& p : plans) {
    w.begin_array();
    for (const Vector3d& q : p.p4) {
      w.begin_array();
      for (Eigen::Index c = 0; c < 3; ++c) w.number(q[c]);
      w.end_array();
    }
    w.end_array();
  }
  w.end_array();
  w.end_object();
}

void write_run(JsonWriter& w, const ReportRun& rr, const sim::Scenario& sc,
               const ReportOptions& options) {
  const sim::RunResult& r = rr.run;
  const std::size_t n = r.samples.size();
  std::vector<model::ArmPoints<double>> points(n);
  for (std::size_t k = 0; k < n; ++k) points[k] = model::arm_points(sc.arm.links, r.samples[k].x);
  const model::TightenedSet xr =
      model::tighten(sc.arm.feasible_set(), sc.arm.disturbance_set().in_arm_space(sc.arm.dt));

  w.begin_object();
  w.field("controller", r.controller);
  w.field("file", rr.file.string());
  w.field("plan_file", rr.plan_file.string());
  w.field("events_file", rr.events_file.string());
  write_events(w, r.events);
  write_samples(w, r.samples);
  write_arm_points(w, points);
  w.key("clearance");  // null where no object is present
  w.array_of(r.samples, [](const sim::Sample& s) { return s.clearance; });
  write_dense(w, rr);
  w.key("floor");
  w.begin_array();
  for (std::size_t k = 0; k < n; ++k)
    w.number(tightened_floor(r, k, sc, points[k], xr, options.footprint_margin));
  w.end_array();
  std::vector<Approach> closest = write_objects(w, r, sc, points);
  std::erase_if(closest, [](const Approach& a) { return std::isinf(a.clearance); });
  std::sort(closest.begin(), closest.end(),
            [](const Approach& a, const Approach& b) { return a.sample < b.sample; });
  write_closest(w, r, closest);
  write_instants(w, r, closest, options);
  write_plans(w, r.plans);
  write_summary(w, r.summary);
  w.end_object();
}

}  // namespace

std::string report_json(const sim::Scenario& sc, std::span<const ReportRun> runs,
                        const ReportOptions& options) {
  const config::ArmConfig& a = sc.arm;
  JsonWriter w;
  w.begin_object();
  w.field("title", options.title);
  w.field("scenario", sc.name);
  w.field("detection_radius", sc.detection_radius);
  w.field("link_radius", sc.link_radius);
  w.field("solve_budget_ms", options.solve_budget_ms);
  w.field("solve_budget_iterations", options.solve_budget_iterations);
  w.field("footprint_margin", options.footprint_margin);
  w.key("arm");
  w.begin_object();
  w.field("name", a.name);
  w.key("links");
  w.begin_array();
  for (double l : {a.links.l1, a.links.l2, a.links.l3}) w.number(l);
  w.end_array();
  write_bounds(w, "joint_bounds", a.joint_bounds);
  write_bounds(w, "rate_bounds", a.rate_bounds);
  w.field("r_arm", a.r_arm);
  w.field("z_min", a.z_min);
  w.field("z_max", a.z_max);
  w.field("delta_v", a.delta_v);
  w.field("delta_z", a.delta_z);
  w.field("dt", a.dt);
  w.field("horizon", a.horizon);
  w.end_object();
  w.key("runs");
  w.begin_array();
  for (const ReportRun& r : runs) write_run(w, r, sc, options);
  w.end_array();
  w.end_object();
  return w.str();
}

}  // namespace rmpc::report
