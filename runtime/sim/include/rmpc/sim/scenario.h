// Scenario: one simulated run, read from a TOML file (examples/scenarios/*.toml): the arm file to
// use, the pick-and-place task, the detection circle, the objects (listed, or drawn from a seeded
// generator), the sensor's error and delay model, the whole-arm safety margin, the baseline's
// radii and the simulation's settings. Every key is required; errors name file, line and key.
// Every number lies in its plausible range (config::limits, given in the message), and the
// loader checks what the physics needs across keys (the task reachable, the detection circle
// enclosing the reach, drawn traffic that can be seen, a run's work within the limits).
// A listed object walks its straight line (velocity), or, with an [objects.motion] table, moves
// as a motion model: waypoints, cart, walker, group, keep_away or approach (motion_paths.h),
// each declaring its top_speed and top_acceleration, which the loader checks the model's
// parameters against; [random.motion] (DrawnMotion) moves the drawn objects likewise.
// Five tables are optional: [faults] (the faults injected, FaultSettings), [guard] (the
// controllers' measurement guard, control::GuardSettings; without it they take every
// measurement as it comes), [solver] (the RMPC's solve budget; without it the defaults of
// control::RmpcSettings), [prediction] (objects = "tracked", the default: each object predicted
// from its track, control::ObjectTracker; "measured": from its latest measurement, the paper's)
// and [monitor] (the safety monitor between controller and arm,
// safety::MonitorSettings; without it every command reaches the arm).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/control/guard_settings.h"
#include "rmpc/control/pick_and_place_task.h"
#include "rmpc/control/solve_budget.h"
#include "rmpc/control/ssm_parameters.h"
#include "rmpc/safety/monitor_settings.h"
#include "rmpc/sim/cylinder.h"
#include "rmpc/sim/drawn_motion.h"
#include "rmpc/sim/fault_settings.h"

namespace rmpc::sim {

struct SensorSettings {
  std::uint64_t seed = 1;
  double delay_min = 0.0;  // measurement delay, drawn each sample in [delay_min, delay_max] (s)
  double delay_max = 0.0;
  // Errors on the measured speed and height are drawn uniformly within the arm's delta_v and
  // delta_z, scaled by this factor in [0, 1] (1: the worst the disturbance set allows).
  double error_scale = 1.0;
};

struct RandomObjects {
  std::uint64_t seed = 1;
  int count = 0;                              // 0: none drawn
  double start_min = 0.0, start_max = 0.0;    // start times (s)
  double height_min = 2.0, height_max = 4.5;  // (m)
  double speed_min = 0.5, speed_max = 1.5;    // (m/s)
  double radius_min = 0.2, radius_max = 0.4;  // (m)
  // Each drawn object starts on the detection circle and walks a straight line that passes the
  // base at a distance drawn in [miss_min, miss_max] (m), so it crosses the arm's reach when
  // miss_max < R_arm and never walks into the base region when miss_min is large enough.
  double miss_min = 2.5, miss_max = 4.5;
  // Tables stand at the pick and the place: a drawn path keeps the object's edge this far (m,
  // horizontally) from both; a drawing that does not is drawn again. 0 lets objects walk through.
  double station_clearance = 0.0;
  std::vector<Eigen::Vector2d> stations;  // the pick and the place (task.pick, task.place)
  std::optional<DrawnMotion> motion;      // [random.motion]; none: straight lines
};

// The RMPC's solve budget ([solver]).
struct SolveSettings {
  control::SolveBudget budget = control::SolveBudget::kIterations;
  int iterations = control::kDefaultSolveBudgetIterations;
  double milliseconds = control::kDefaultSolveBudgetMs;
};

struct Scenario {
  std::string name;
  std::filesystem::path arm_file;  // resolved against the scenario file's folder
  config::ArmConfig arm;
  control::PickAndPlaceTask task;
  double detection_radius = 8.0;  // objects inside it are measured (m)
  std::vector<Cylinder> objects;  // listed ones, then drawn ones
  std::size_t listed_objects = 0;
  RandomObjects random;
  SensorSettings sensor;
  double link_radius = 0.1;  // L1, L2, L3 are capsules of this radius (m)
  control::SsmParameters ssm;
  double max_time = 300.0;  // the run stops here if the task is not done (s)
  int substeps = 10;        // clearance checks per control sample
  FaultSettings faults;
  std::optional<control::GuardSettings> guard;  // detection_radius set to the scenario's
  SolveSettings solve;
  bool track_objects = true;  // [prediction] objects: "tracked" (true) or "measured"
  std::optional<safety::MonitorSettings> monitor;
  // The arm's joints at t = 0: the start of the task's nominal trajectory (task.home with the
  // gripper vertical, control::NominalTrajectory::start_state()).
  model::Joints<double> x0 = model::Joints<double>::Zero();
  // What the file asks for that is valid but probably not meant, each worded
  // "<file>:<line>: warning: <key>: <what it means>" (e.g. a sensor delay at or beyond the
  // horizon's length); the commands print them before running.
  std::vector<std::string> warnings;
};

// a_max, the largest acceleration any object of the scenario may have (m/s^2): the motions'
// declared top_acceleration, 0 when every object walks a straight line. The worst object Z
// (the robust invariant set) is built for; each object's prediction uses its own
// (Cylinder::acceleration_bound, as measured).
double acceleration_bound(const Scenario& scenario);

// The samples a run of the scenario simulates at most: max_time / dt, rounded up.
std::int64_t max_samples(const Scenario& scenario);

// What of a run of the scenario exceeds the work limits of config::limits (samples, samples
// times substeps, samples times objects), or nothing when it is within them. The loader refuses
// such a scenario at simulation.max_time; the simulator before it starts.
std::optional<std::string> run_limit_excess(const Scenario& scenario);

// The objects as the simulator moves them: the scenario's, each faults.speed_factor times faster
// along the same line, present from its t_start over its span divided by the factor (so it walks
// the same stretch of path).
std::vector<Cylinder> moving_objects(const Scenario& scenario);

// Throws config::ConfigError naming the file, line and key (as the arm loader does), also for
// errors in the arm file it names. The task is checked by building its nominal trajectory: a
// task point out of reach (with the gripper vertical) is reported at its key, any other
// objection of control::NominalTrajectory at the [task] table.
Scenario load_scenario(const std::filesystem::path& path);

// The same scenario with its random objects drawn anew and its sensor errors from `seed` (both
// random.seed and sensor.seed set to it), for seeded batches of scenarios.
Scenario reseeded(const Scenario& scenario, std::uint64_t seed);
Scenario parse_scenario(std::string_view toml_text, std::string_view source_name,
                        const std::filesystem::path& base_dir);

}  // namespace rmpc::sim
