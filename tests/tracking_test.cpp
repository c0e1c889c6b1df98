// Object tracking in the closed loop: beside people standing 0.5 m from the pick and the place
// the task finishes with both controllers; over seeded batches of every motion model
// (examples/scenarios/motion-*.toml) the tracked predictions hold the truth: zero prediction
// misses; and a person walking out from the base along the extended arm, its track narrow, does
// not touch the moving arm; nor do people walking through the base region, whatever the protective
// stop anticipates.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>

#include "closed_loop.h"
#include "default_arm_whole_n20.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"

namespace {

using rmpc::sim::RunResult;
using rmpc::sim::Scenario;

const std::filesystem::path kScenarios =
    std::filesystem::path(RMPC_SOURCE_DIR) / "examples" / "scenarios";
const std::filesystem::path kTestData = std::filesystem::path(RMPC_SOURCE_DIR) / "tests" / "data";

RunResult run(const std::string& controller, const Scenario& sc) {
  return rmpc_test::closed_loop(controller, sc);
}

}  // namespace

TEST_CASE("people standing 0.5 m from the pick and the place: the task finishes") {
  const Scenario sc = rmpc::sim::load_scenario(kScenarios / "standing-by-the-place.toml");
  REQUIRE(sc.track_objects);
  for (const std::string controller : {"rmpc", "ssm"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    CHECK(r.summary.task_done);
    CHECK(r.summary.collisions == 0);
    CHECK(r.summary.prediction_misses == 0);
    CHECK(r.summary.predictions_checked > 0);
  }
}

TEST_CASE("every motion model, seeded: the tracked predictions hold the truth") {
  // Seeds 1 to 4 of each: the baseline checks stage 0 of every object at every sample, the RMPC
  // every stage of the horizon (the runs of 1 and 2).
  for (const char* name : {"motion-approach", "motion-cart", "motion-group", "motion-stop-and-go",
                           "motion-walker", "motion-waypoints"}) {
    const Scenario base = rmpc::sim::load_scenario(kScenarios / (std::string(name) + ".toml"));
    REQUIRE(base.track_objects);
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
      for (const std::string controller : {"rmpc", "ssm"}) {
        if (controller == "rmpc" && seed > 2) continue;
        INFO(name << ", seed " << seed << ", " << controller);
        const RunResult r = run(controller, rmpc::sim::reseeded(base, seed));
        CHECK(r.summary.prediction_misses == 0);
        CHECK(r.summary.predictions_checked > 0);
      }
  }
}

TEST_CASE("a person walking out from the base along the extended arm: no contact while it moves") {
  // After the protective stop it causes, the object is in the arm's plane with its velocity
  // pinned by its track; the arm can neither retract nor lift over it in time and must turn away.
  const Scenario sc = rmpc::sim::load_scenario(kTestData / "late-walker-along-the-arm.toml");
  REQUIRE(sc.track_objects);
  const RunResult r = run("rmpc", sc);
  CHECK(r.summary.task_done);
  CHECK(r.summary.stops_at_base >= 1);  // the situation: it walked through the base region
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.min_clearance > 0.0);
  CHECK(r.summary.prediction_misses == 0);
}

TEST_CASE("a person walking past the back of the base while L1 can lean back: no contact") {
  // Retracting for the tall one, the plan leans L1 back (P2 behind the base) while the base
  // turns; the bearing keeps the stretch of the plane behind the base out of the walker's sector.
  const Scenario sc = rmpc::sim::load_scenario(kTestData / "late-object-behind-the-base.toml");
  REQUIRE(sc.track_objects);
  const RunResult r = run("rmpc", sc);
  CHECK(r.summary.task_done);
  CHECK(r.summary.time_rmpc > 0.0);  // the situation: the RMPC steers past both
  bool leaned_back = false;          // and L1 leans back (alpha > 0: P2 behind the base)
  for (const rmpc::sim::Sample& s : r.samples)
    leaned_back = leaned_back || (s.mode == rmpc::control::Mode::kRmpc && s.x[0] > 0.1);
  CHECK(leaned_back);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.min_clearance > 0.0);
  CHECK(r.summary.prediction_misses == 0);
}

TEST_CASE(
    "people walking through the base region: every moving sample clear, whatever the stop's "
    "anticipation") {
  // The protective stop begins when the sample's command could bring the arm into the reach of
  // an object at the base; stop_horizon only adds an earlier stop. Safety rests on the first.
  const Scenario sc = rmpc::sim::load_scenario(kTestData / "walkers-through-the-base.toml");
  REQUIRE(rmpc::control::RmpcSettings{}.stop_horizon == 0.0);
  double stopped_at[2] = {0.0, 0.0};
  for (const double horizon : {0.0, 0.5, 1.0}) {
    INFO("stop_horizon " << horizon);
    rmpc::control::RmpcSettings settings = rmpc::sim::rmpc_settings(sc);
    settings.stop_horizon = horizon;
    rmpc::control::RmpcController rmpc(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                       RMPC_SOLVER_PACKAGE(default_arm_whole_n20_), settings);
    const RunResult r = rmpc::sim::Simulator(sc).run(rmpc);
    CHECK(r.summary.task_done);
    CHECK(r.summary.stops_at_base >= 1);  // the situation: nothing but a stop keeps clear
    CHECK(r.summary.collisions == 0);
    CHECK(r.summary.prediction_misses == 0);
    if (horizon == 0.0) stopped_at[0] = r.summary.time_stopped;
    if (horizon == 1.0) stopped_at[1] = r.summary.time_stopped;
  }
  // Anticipating only what the sample's motion needs, the arm stands for less time.
  CHECK(stopped_at[0] < stopped_at[1]);
}
