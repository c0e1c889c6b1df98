// Blocked stations in the closed loop, for both controllers: an object standing on the place keeps
// the arm from it, which the run records (a blocked event naming the object and the station, an
// unblocked one when the arm goes on); the RMPC waits at its waiting pose, retracted towards home,
// and the task finishes once the object has gone. An object that never goes leaves the task
// unfinished, and the summary says why; the reason survives the run file.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "default_arm_whole_n20.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"
#include "scratch_dir.h"

namespace {

using rmpc::sim::RunEvent;
using rmpc::sim::RunEventKind;
using rmpc::sim::RunResult;
using rmpc::sim::Scenario;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The paper's task with one person (0.3 m, 1.8 m tall) standing on the place from the start until
// `leaves` (s), and the run cut at max_time.
Scenario standing_on_place(double leaves, double max_time) {
  Scenario sc = rmpc::sim::load_scenario(RMPC_SOURCE_DIR "/examples/scenarios/paper.toml");
  rmpc::sim::Cylinder person;
  person.p0 = sc.task.place.head<2>();
  person.radius = 0.3;
  person.height = 1.8;
  person.t_end = leaves;
  sc.objects = {person};
  sc.max_time = max_time;
  return sc;
}

RunResult run(const std::string& controller, const Scenario& sc) {
  rmpc::control::NominalTrajectory trajectory(sc.arm, sc.task);
  if (controller == "ssm") {
    rmpc::control::SsmController ssm(sc.arm, std::move(trajectory), sc.ssm, {}, sc.guard);
    return rmpc::sim::Simulator(sc).run(ssm);
  }
  rmpc::control::RmpcController rmpc(sc.arm, std::move(trajectory),
                                     RMPC_SOLVER_PACKAGE(default_arm_whole_n20_),
                                     rmpc::sim::rmpc_settings(sc));
  return rmpc::sim::Simulator(sc).run(rmpc);
}

std::vector<RunEvent> of_kind(const RunResult& r, RunEventKind kind) {
  std::vector<RunEvent> out;
  std::copy_if(r.events.begin(), r.events.end(), std::back_inserter(out),
               [&](const RunEvent& e) { return e.kind == kind; });
  return out;
}

}  // namespace

TEST_CASE("an object standing on the place for a while: blocked, then unblocked, and done") {
  const double leaves = 25.0;
  const Scenario sc = standing_on_place(leaves, 150.0);
  for (const char* controller : {"rmpc", "ssm"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    REQUIRE(r.summary.task_done);
    CHECK(r.summary.unfinished.empty());
    CHECK(r.summary.collisions == 0);
    const auto blocked = of_kind(r, RunEventKind::kBlocked);
    const auto unblocked = of_kind(r, RunEventKind::kUnblocked);
    REQUIRE(blocked.size() == 1);
    REQUIRE(unblocked.size() == 1);
    CHECK(blocked[0].object == 0);
    CHECK(blocked[0].cause == "place");
    CHECK(unblocked[0].cause == "place");
    CHECK(blocked[0].t < leaves);
    CHECK(blocked[0].t > 0.0);
    // Going on once it has gone (the way to the place checked clear first).
    CHECK(unblocked[0].t >= leaves);
    CHECK(unblocked[0].t <= leaves + 5.0);
    CHECK(r.summary.blocks == 1);
    CHECK(r.summary.time_blocked == Approx(unblocked[0].t - blocked[0].t));
  }
}

TEST_CASE("the RMPC waits for an object on the station retracted to home's radius and bearing") {
  const Scenario sc = standing_on_place(kInf, 45.0);
  const RunResult r = run("rmpc", sc);
  const auto blocked = of_kind(r, RunEventKind::kBlocked);
  REQUIRE(blocked.size() == 1);
  const Eigen::Vector3d home = sc.task.home;
  // Some seconds after it reported the blockage, the end effector is tucked in at home's radius
  // and bearing, far from the place, and stays so.
  for (const rmpc::sim::Sample& s : r.samples) {
    if (s.t < blocked[0].t + 10.0) continue;
    CHECK(s.p4.head<2>().norm() <= home.head<2>().norm() + 0.05);
    CHECK(std::abs(s.x[3] - std::atan2(home.y(), home.x())) <= 0.05);
  }
  CHECK(r.summary.collisions == 0);
}

TEST_CASE("an object that never leaves the place: unfinished, and the summary names it") {
  const Scenario sc = standing_on_place(kInf, 60.0);
  for (const char* controller : {"rmpc", "ssm"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    REQUIRE_FALSE(r.summary.task_done);
    const auto blocked = of_kind(r, RunEventKind::kBlocked);
    REQUIRE(blocked.size() == 1);
    CHECK(of_kind(r, RunEventKind::kUnblocked).empty());
    CHECK(r.summary.blocks == 1);
    CHECK(r.summary.time_blocked == Approx(r.t_final - blocked[0].t));
    CHECK(r.summary.outcome() == rmpc::sim::RunSummary::Outcome::kBlocked);
    CHECK(r.summary.unfinished ==
          fmt::format("blocked at the place by object 0 since {:.1f} s", blocked[0].t));

    // The run file keeps the reason (its first line) and the events (beside it).
    const auto dir = rmpc_test::scratch_dir("blocked_station_test", controller);
    const auto path = dir / "run.csv";
    rmpc::sim::write_run_csv(path, r);
    rmpc::sim::write_events_csv(rmpc::sim::events_csv_path(path), r);
    RunResult back = rmpc::sim::read_run_csv(path);
    CHECK(back.summary.unfinished == r.summary.unfinished);
    rmpc::sim::read_events_csv(rmpc::sim::events_csv_path(path), back);
    CHECK(back.summary.unfinished == r.summary.unfinished);
    CHECK(back.summary.blocks == 1);
    CHECK(back.summary.time_blocked == Approx(r.summary.time_blocked));
  }
}

TEST_CASE("a run file without the unfinished key still reads, the reason found from its events") {
  RunResult r = run("ssm", standing_on_place(kInf, 30.0));
  REQUIRE_FALSE(r.summary.task_done);
  const auto dir = rmpc_test::scratch_dir("blocked_station_test", "older");
  const auto path = dir / "run.csv";
  const std::string reason = r.summary.unfinished;
  r.summary.unfinished.clear();  // written as an older rmpc did, without the key
  rmpc::sim::write_run_csv(path, r);
  rmpc::sim::write_events_csv(rmpc::sim::events_csv_path(path), r);
  RunResult back = rmpc::sim::read_run_csv(path);
  CHECK(back.summary.unfinished.empty());
  rmpc::sim::read_events_csv(rmpc::sim::events_csv_path(path), back);
  CHECK(back.summary.unfinished == reason);
}

TEST_CASE("a run not done and not blocked says its time ran out, or the stop it ended in") {
  Scenario sc = standing_on_place(kInf, 5.0);
  sc.objects.clear();
  const RunResult short_run = run("ssm", sc);
  REQUIRE_FALSE(short_run.summary.task_done);
  CHECK(short_run.summary.unfinished == "time ran out");
  CHECK(short_run.summary.outcome() == rmpc::sim::RunSummary::Outcome::kTimeRanOut);
  // A person standing beside the base from the start: the baseline stops at once, in its
  // critical region, before any station.
  rmpc::sim::Cylinder beside;
  beside.p0 = Eigen::Vector2d(1.5, -1.5);
  beside.radius = 0.3;
  beside.height = 1.8;
  sc.objects = {beside};
  sc.max_time = 10.0;
  const RunResult stopped = run("ssm", sc);
  REQUIRE_FALSE(stopped.summary.task_done);
  CHECK(stopped.summary.unfinished.starts_with("protective stop (critical region) since "));
}
