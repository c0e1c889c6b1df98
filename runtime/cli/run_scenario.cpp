#include "run_scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rmpc/builder/package_builder.h"
#include "rmpc/campaign/closed_loop_run.h"
#include "rmpc/control/arm_envelope.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/robust_invariant_set.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/run_summary.h"
#include "rmpc/sim/time_lost.h"

namespace rmpc::cli {
namespace {

// The scenario file's warnings, on stderr before its first run: once per process, as a batch
// runs variants of the same file many times.
void print_warnings(const sim::Scenario& sc) {
  static std::mutex mutex;  // runs may be made on several threads
  static std::set<std::string> printed;
  const std::lock_guard lock(mutex);
  for (const std::string& w : sc.warnings)
    if (printed.insert(w).second) fmt::print(stderr, "{}\n", w);
}

}  // namespace

builder::PackageBuildOptions announced_build_options() {
  builder::PackageBuildOptions build;
  build.formulation = nlp::Formulation::kWholeArmRmpc;
  build.on_build = [](const std::string& name, const std::filesystem::path& dir, bool rebuild) {
    // Runs may be made on several threads; the cache's lock lets one of them build.
    static std::mutex mutex;
    static std::set<std::string> announced;
    const std::lock_guard lock(mutex);
    if (rebuild || !announced.insert(dir.string()).second) return;
    fmt::print(stderr,
               "rmpc: building the solver package {} (first use of this arm and horizon), "
               "cached in {}\n",
               name, dir.string());
  };
  return build;
}

sim::RunResult run_scenario(std::string_view controller, const sim::Scenario& sc) {
  print_warnings(sc);
  if (controller != "rmpc") return campaign::closed_loop_run(controller, sc, nullptr);
  const builder::BuiltPackage package = builder::build_package(sc.arm, announced_build_options());
  if (!package.rebuilt_because.empty())
    fmt::print(stderr, "rmpc: the cached solver package was rebuilt: {}\n",
               package.rebuilt_because);
  return campaign::closed_loop_run(controller, sc, &package.library.package());
}

std::optional<double> no_object_time(std::string_view controller, const sim::Scenario& sc) {
  const sim::RunSummary s = run_scenario(controller, sim::without_objects(sc)).summary;
  if (!s.task_done) return std::nullopt;
  return s.completion_time;
}

namespace {

// "12.30 s", or why there is no such time.
std::string seconds_or(std::optional<double> t, const char* otherwise) {
  return t ? fmt::format("{:.2f} s", *t) : std::string(otherwise);
}

std::optional<double> lost(const sim::RunSummary& run, std::optional<double> no_objects) {
  if (!run.task_done || !no_objects) return std::nullopt;
  return run.completion_time - *no_objects;
}

}  // namespace

void print_time_lost(std::FILE* out, const sim::RunSummary& run, std::optional<double> no_objects) {
  fmt::print(out, "completion time with no objects: {} (the scenario's objects removed)\n",
             seconds_or(no_objects, "not done"));
  fmt::print(out, "time lost to the objects: {}\n",
             seconds_or(lost(run, no_objects), "- (a task not done)"));
}

void print_time_lost_pair(std::FILE* out, const sim::RunSummary& rmpc,
                          std::optional<double> rmpc_no_objects, const sim::RunSummary& ssm,
                          std::optional<double> ssm_no_objects) {
  fmt::print(out,
             "completion time with no objects rmpc/ssm: {} / {} (the scenario's objects removed)\n",
             seconds_or(rmpc_no_objects, "not done"), seconds_or(ssm_no_objects, "not done"));
  const std::optional<double> a = lost(rmpc, rmpc_no_objects), b = lost(ssm, ssm_no_objects);
  fmt::print(out, "time lost to the objects rmpc/ssm: {} / {}\n",
             seconds_or(a, "- (a task not done)"), seconds_or(b, "- (a task not done)"));
  const std::optional<double> ratio = a && b ? sim::lost_ratio(*a, *b) : std::nullopt;
  if (ratio)
    fmt::print(out, "time lost rmpc/ssm: {:.3f} (the target: at most 0.3)\n", *ratio);
  else if (a && b)
    fmt::print(out, "time lost rmpc/ssm: - (the baseline lost less than {:g} s)\n",
               sim::kLostRatioMinimum);
}

namespace {

// The closest an object's axis comes to the base while it is there: along its line, or its
// path's segments (at each one's ends and where its velocity is across the base); 0 for a
// reactive object, which may walk up to anywhere.
double closest_to_base(const sim::Cylinder& c) {
  const auto along = [](const Eigen::Vector2d& p, const Eigen::Vector2d& v, double span) {
    const double speed2 = v.squaredNorm();
    double t = std::max(0.0, speed2 > 0.0 ? -p.dot(v) / speed2 : 0.0);
    if (std::isfinite(span)) t = std::min(t, span);
    return (p + v * t).norm();
  };
  if (c.reactive()) return 0.0;
  if (c.path.empty()) return along(c.p0, c.v, c.t_end - c.t_start);
  double miss = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.path.size(); ++i) {
    const sim::MotionSegment& g = c.path[i];
    const double end = std::min(i + 1 < c.path.size() ? c.path[i + 1].t0 : c.t_end, c.t_end);
    if (!(end > g.t0) && i + 1 < c.path.size()) continue;
    // A constant acceleration bends the line away from p + v t by at most a t^2 / 2.
    const double span = end - g.t0;
    const double sag = std::isfinite(span) ? 0.5 * g.a.norm() * span * span : 0.0;
    miss = std::min(miss, std::max(0.0, along(g.p, g.v, span) - sag));
    if (std::isfinite(span)) miss = std::min(miss, g.position(end).norm());
  }
  return miss;
}

// The task's time with no objects, and how hard the nominal trajectory drives the joints.
void print_nominal_figures(std::FILE* out, const config::ArmConfig& arm,
                           const control::NominalTrajectory& trajectory) {
  std::vector<Eigen::Vector3d> p4;
  p4.reserve(static_cast<std::size_t>(trajectory.sample_count()));
  for (int k = 0; k < trajectory.sample_count(); ++k)
    p4.push_back(model::end_effector(arm.links, trajectory.sample(k)));
  fmt::print(out,
             "nominal trajectory (no objects): {:.1f} s, {} cycles of {:.1f} s; rates up to "
             "{:.2f} and rate changes up to {:.2f} of the arm's bounds; jerk up to {:.0f} rad/s^3 "
             "(joints), RMS {:.1f} m/s^3 (P4)\n",
             trajectory.duration(), trajectory.cycles(), trajectory.cycle_duration(),
             trajectory.max_rate_ratio(), trajectory.max_acceleration_ratio(),
             trajectory.max_jerk(), sim::rms_jerk(p4, trajectory.dt()));
}

}  // namespace

void print_invariant_set_check(std::FILE* out, const sim::Scenario& sc) {
  control::RobustInvariantSetParameters z;
  z.detection_radius = sc.detection_radius;
  z.clearance = sc.link_radius;
  z.object_acceleration = sim::acceleration_bound(sc);
  // Ask for the objects the RMPC flies over; those it cannot clear it retracts from.
  const control::RmpcSettings settings = sim::rmpc_settings(sc);  // as rmpc simulate runs
  const double lift = control::arm_envelope(sc.arm).lift_limit;
  z.object_height = 0.0;
  z.object_speed = sc.random.count > 0 ? sc.random.speed_max : 0.0;
  z.object_radius = sc.random.count > 0 ? sc.random.radius_max : 0.0;
  // And those it retracts from: inside what the paths' least miss distance leaves free.
  double miss = sc.random.count > 0 ? sc.random.miss_min : std::numeric_limits<double>::infinity();
  for (const sim::Cylinder& c : sc.objects) {
    z.object_speed = std::max(z.object_speed, c.speed_bound());
    z.object_radius = std::max(z.object_radius, c.radius);
    if (c.height + sc.arm.delta_z + settings.height_margin <= lift - settings.lift_reserve)
      z.object_height = std::max(z.object_height, c.height);
    miss = std::min(miss, closest_to_base(c));
  }
  if (std::isfinite(miss))
    z.retract_radius = std::max(0.0, miss - z.object_radius - sc.link_radius - settings.margin);
  const control::RobustInvariantSet set(sc.arm, z);
  const control::NominalTrajectory trajectory(sc.arm, sc.task);
  print_nominal_figures(out, sc.arm, trajectory);
  const std::optional<double> exit = set.first_exit(trajectory);
  fmt::print(out,
             "robust invariant set Z (lift over {:.2f} m or retract inside {:.2f} m, within {} "
             "samples of an object at {:.2f} m/s): ",
             z.object_height, z.retract_radius, set.available_steps(), z.object_speed);
  if (!exit)
    fmt::print(out, "the nominal trajectory stays inside\n");
  else
    fmt::print(out, "the nominal trajectory leaves it at s = {:.1f} s ({})\n", *exit,
               control::phase_name(trajectory.phase(*exit)));
  // Z is made for the speeds the scenario gives; the faults may make the objects faster.
  if (sc.faults.speed_factor != 1.0)
    fmt::print(out,
               "the objects move {:g} times as fast as the scenario gives ([faults] "
               "speed_factor): beyond what Z and the controllers assume\n",
               sc.faults.speed_factor);
}

}  // namespace rmpc::cli
