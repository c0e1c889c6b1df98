// Faults injected into the closed loop of a short scenario (examples/scenarios/short.toml with
// the tables of each test appended), and what both controllers make of them with their guard:
// refused, predicted and counted measurements, protective stops and fallbacks with their cause,
// a plant unlike the model. Runs are a function of their scenario and seed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "closed_loop.h"
#include "default_arm_whole_n20.h"
#include "file_text.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/fault_injector.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/sensor_model.h"
#include "rmpc/sim/simulator.h"

namespace {

using rmpc::control::FallbackCause;
using rmpc::control::Mode;
using rmpc::control::StopCause;
using rmpc::sim::RunEventKind;
using rmpc::sim::RunResult;
using rmpc::sim::Scenario;

const std::filesystem::path kScenarios =
    std::filesystem::path(RMPC_SOURCE_DIR) / "examples" / "scenarios";

constexpr std::string_view kGuard = R"(
[guard]
max_speed = 2.0
max_age = 0.5
predict_limit = 1.0
position_tolerance = 0.1
)";

constexpr std::string_view kMonitor = R"(
[monitor]
object_speed = 1.6
lag = 0.0
margin = 0.1
position_tolerance = 0.1
)";

std::string scenario_text(const char* file = "short.toml") {
  return rmpc_test::file_text(kScenarios / file);
}

// short.toml (or `file`) with `tables` appended.
Scenario with(std::string_view tables, const char* file = "short.toml") {
  return rmpc::sim::parse_scenario(scenario_text(file) + std::string(tables), "with-faults.toml",
                                   kScenarios);
}

RunResult run(const std::string& controller, const Scenario& sc) {
  return rmpc_test::closed_loop(controller, sc);
}

int count(const RunResult& r, RunEventKind kind, std::string_view cause = {}) {
  return static_cast<int>(std::count_if(r.events.begin(), r.events.end(), [&](const auto& e) {
    return e.kind == kind && (cause.empty() || e.cause == cause);
  }));
}

bool same_rows(const RunResult& a, const RunResult& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (std::size_t k = 0; k < a.samples.size(); ++k)
    if (a.samples[k].x != b.samples[k].x || a.samples[k].u != b.samples[k].u ||
        a.samples[k].mode != b.samples[k].mode)
      return false;
  return true;
}

}  // namespace

TEST_CASE("the guard lets clean measurements through: the same rows as without it") {
  const Scenario plain = with("");
  const Scenario guarded = with(kGuard);
  for (const char* controller : {"ssm", "rmpc"}) {
    INFO(controller);
    const RunResult a = run(controller, plain), b = run(controller, guarded);
    CHECK(same_rows(a, b));
    CHECK(b.summary.measurements_rejected == 0);
    CHECK(b.summary.faults_injected == 0);
  }
}

TEST_CASE("a dropout of all objects beyond the guard's limit: a protective stop, object lost") {
  // Both objects are near the arm's path at 5 s; 15 samples without a measurement is 1.5 s.
  const Scenario sc = with(std::string(kGuard) + R"(
[faults.dropout]
rate = 0.0
samples = 15
object = -1
times = [5.0]
)");
  for (const char* controller : {"ssm", "rmpc"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    CHECK(count(r, RunEventKind::kDropout) == 1);
    CHECK(count(r, RunEventKind::kPredicted) > 0);
    CHECK(count(r, RunEventKind::kStop, "object lost") == 1);
    CHECK(r.summary.stops_object_lost == 1);
    int lost = 0;
    for (const auto& s : r.samples) {
      if (s.stop_cause != StopCause::kObjectLost) continue;
      ++lost;
      CHECK(s.mode == Mode::kStopped);
      CHECK(s.u.isZero());
      CHECK(s.t > 5.95);  // the last valid at 4.9 s, predicted 1.1 s by 6.0 s
      // Until the sensor is back (6.5 s) and the way back to the plan is clear: the RMPC turned
      // the arm out of an object's sector before the stop, and rejoins from there.
      CHECK(s.t < 7.6);
    }
    CHECK(lost >= 4);
    CHECK(r.summary.task_done);
    CHECK(r.summary.collisions == 0);
  }
  // Without the guard nothing notices: the controllers take the empty measurements as they come.
  Scenario unguarded = sc;
  unguarded.guard.reset();
  const RunResult r = run("ssm", unguarded);
  CHECK(count(r, RunEventKind::kDropout) == 1);
  CHECK(r.summary.stops_object_lost == 0);
  CHECK(r.summary.predictions == 0);
}

TEST_CASE("NaN and infinite positions: refused, predicted and counted") {
  const Scenario sc = with(std::string(kGuard) + "\n[faults.invalid]\nrate = 0.1\n");
  for (const char* controller : {"ssm", "rmpc"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    const int injected = count(r, RunEventKind::kInvalid);
    // The sample at which a controller finds the task done, its last, it reads no measurement.
    const double last = r.summary.completion_time - 1.5 * sc.arm.dt;
    const auto seen = std::count_if(r.events.begin(), r.events.end(), [&](const auto& e) {
      return e.kind == RunEventKind::kInvalid && e.t < last;
    });
    CHECK(injected > 10);
    CHECK(count(r, RunEventKind::kRejected, "non-finite") == seen);
    CHECK(r.summary.measurements_rejected == seen);
    CHECK(r.summary.faults_injected == injected);
    CHECK(r.summary.predictions >= injected - 2);  // but for a first report, never valid
    CHECK(r.summary.collisions == 0);
    CHECK(r.summary.task_done);
  }
}

TEST_CASE("outliers far beyond the error bound are refused as impossible jumps") {
  const Scenario sc =
      with(std::string(kGuard) + "\n[faults.outlier]\nrate = 0.05\ndistance = 4.0\n");
  for (const char* controller : {"ssm", "rmpc"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    const int injected = count(r, RunEventKind::kOutlier);
    CHECK(injected > 5);
    CHECK(count(r, RunEventKind::kRejected, "impossible jump") >= injected - 2);
    CHECK(r.summary.collisions == 0);
    CHECK(r.summary.task_done);
  }
}

TEST_CASE("a frozen sensor's repeated reports are refused as stale") {
  const Scenario sc = with(std::string(kGuard) + "\n[faults.frozen]\nrate = 0.03\nsamples = 5\n");
  const RunResult r = run("ssm", sc);
  const int frozen = count(r, RunEventKind::kFrozen);
  CHECK(frozen > 3);
  CHECK(count(r, RunEventKind::kRejected, "stale") >= frozen);
  CHECK(r.summary.collisions == 0);
}

TEST_CASE("frames later than delay_max are refused as too old") {
  const Scenario sc = with(std::string(kGuard) + "\n[faults.late]\nrate = 0.1\nextra = 1.0\n");
  const RunResult r = run("ssm", sc);
  CHECK(count(r, RunEventKind::kLate) > 10);
  CHECK(count(r, RunEventKind::kRejected, "too old") > 10);
  for (const auto& e : r.events)  // only at the samples of a late frame
    if (e.cause == "too old")
      CHECK(std::any_of(r.events.begin(), r.events.end(), [&](const auto& l) {
        return l.kind == RunEventKind::kLate && l.t == e.t;
      }));
}

TEST_CASE("every 3rd solve failing: fallbacks with the cause 'injected'") {
  const Scenario sc = with("\n[faults.solver]\nfail_every = 3\nslow_every = 0\n");
  const RunResult r = run("rmpc", sc);
  int asked = 0, injected = 0;
  for (const auto& s : r.samples) {
    if (!s.solved && s.cause != FallbackCause::kInjected) continue;
    ++asked;
    const bool third = asked % 3 == 0;
    CHECK((s.cause == FallbackCause::kInjected) == third);
    if (third) {
      CHECK(s.fallback);
      CHECK_FALSE(s.solved);
      ++injected;
    }
  }
  CHECK(injected >= 3);
  CHECK(r.summary.fallbacks_injected == injected);
  CHECK(count(r, RunEventKind::kFallback, "injected") == injected);
  CHECK(r.summary.collisions == 0);
  CHECK(r.summary.min_clearance > 0.0);
}

TEST_CASE("every 4th solve over its budget: fallbacks with the cause 'injected over budget'") {
  const Scenario sc = with("\n[faults.solver]\nfail_every = 0\nslow_every = 4\n");
  const RunResult r = run("rmpc", sc);
  int solves = 0, slow = 0;
  for (const auto& s : r.samples) {
    if (!s.solved) continue;
    ++solves;
    CHECK((s.cause == FallbackCause::kInjectedSlow) == (solves % 4 == 0));
    slow += s.cause == FallbackCause::kInjectedSlow ? 1 : 0;
  }
  CHECK(slow >= 2);
  CHECK(r.summary.fallbacks_injected == slow);
  CHECK(r.summary.collisions == 0);
}

TEST_CASE("the solve budget is a scenario key") {
  const Scenario sc =
      with("\n[solver]\nbudget = \"iterations\"\niterations = 1\nmilliseconds = 80\n");
  const auto settings = rmpc::sim::rmpc_settings(sc);
  CHECK(settings.solve_budget_iterations == 1);
  const RunResult r = run("rmpc", sc);
  CHECK(r.summary.fallbacks > 0);
  CHECK(r.summary.fallbacks_over_iterations == r.summary.fallbacks);
}

TEST_CASE("a plant that lags: the RMPC keeps clear and finishes close to the ideal plant") {
  const RunResult ideal = run("rmpc", with(""));
  REQUIRE(ideal.summary.task_done);
  const char* plants[] = {
      "\n[faults.plant]\nactuator = \"lag\"\ntau = 0.1\njoint_noise = 0.0\n",
      "\n[faults.plant]\nactuator = \"second-order\"\nomega = 10.0\nzeta = 0.8\n"
      "accel_max = 8.0\njoint_noise = 0.0\n"};
  for (const char* plant : plants) {
    INFO(plant);
    const RunResult r = run("rmpc", with(plant));
    CHECK(r.summary.min_clearance > 0.0);
    CHECK(r.summary.collisions == 0);
    REQUIRE(r.summary.task_done);
    CHECK(r.summary.completion_time <= 1.1 * ideal.summary.completion_time);
    CHECK_FALSE(same_rows(r, ideal));  // the plant is not the model
  }
}

TEST_CASE("errors beyond the bound: the sensor draws within error_factor times delta_v") {
  const Scenario sc = with("\n[faults]\nerror_factor = 3.0\n");
  const rmpc::sim::SensorModel sensor(sc);
  CHECK(sensor.velocity_error_bound() == Approx(3.0 * sc.sensor.error_scale * sc.arm.delta_v));
  CHECK(sensor.height_error_bound() == Approx(3.0 * sc.sensor.error_scale * sc.arm.delta_z));
}

TEST_CASE("speed_factor: the objects walk the same stretch of their line that much faster") {
  Scenario sc = with("");
  sc.objects[0].t_start = 2.0;
  sc.objects[0].t_end = 8.0;
  sc.faults.speed_factor = 2.0;
  const auto moving = rmpc::sim::moving_objects(sc);
  REQUIRE(moving.size() == sc.objects.size());
  CHECK(moving[0].v == 2.0 * sc.objects[0].v);
  CHECK(moving[0].t_start == 2.0);
  CHECK(moving[0].t_end == 5.0);
  CHECK(moving[0].position(5.0) == sc.objects[0].position(8.0));
  CHECK(std::isinf(moving[1].t_end));
  sc.faults.speed_factor = 1.0;
  CHECK(rmpc::sim::moving_objects(sc)[0].v == sc.objects[0].v);
}

TEST_CASE("objects faster than the scenario says: refused as impossible jumps, then a stop") {
  // 0.6 and 0.5 m/s listed, 3.6 and 3.0 m/s walked: beyond the guard's 2 m/s, which the
  // controllers keep assuming.
  const Scenario sc = with(std::string(kGuard) + "\n[faults]\nspeed_factor = 6.0\n");
  REQUIRE(sc.faults.speed_factor == 6.0);
  for (const char* controller : {"ssm", "rmpc"}) {
    INFO(controller);
    const RunResult r = run(controller, sc);
    for (const std::size_t k : {std::size_t{0}, std::size_t{10}, std::size_t{20}}) {
      const double t = r.samples[k].t;
      CHECK((r.object(k, 0).position - (sc.objects[0].p0 + 6.0 * t * sc.objects[0].v)).norm() <
            1e-12);
    }
    CHECK(count(r, RunEventKind::kRejected, "impossible jump") > 10);
    CHECK(count(r, RunEventKind::kStop, "object lost") >= 1);
    CHECK(r.summary.collisions == 0);
    CHECK(r.summary.task_done);
  }
}

TEST_CASE("position and joint noise stay within their bounds; missed detections are dropped") {
  Scenario sc = with(
      "\n[faults]\nposition_noise = 0.05\n[faults.missed]\nrate = 0.2\n"
      "[faults.plant]\nactuator = \"zoh\"\njoint_noise = 0.01\n");
  rmpc::sim::SensorModel sensor(sc);
  rmpc::sim::FaultInjector faults(sc.faults, sc.sensor.seed, sc.objects.size(), sc.arm.dt);
  std::vector<rmpc::sim::RunEvent> events;
  int missed = 0, seen = 0;
  for (int k = 0; k < 200; ++k) {
    const double t = k * sc.arm.dt;
    rmpc::control::Measurement clean, m;
    rmpc::sim::SensorModel twin = sensor;
    twin.measure(t, sc.x0, sc.objects, clean);
    sensor.measure(t, sc.x0, sc.objects, m);
    const std::size_t before = events.size();
    faults.apply(m, events);
    CHECK((m.x - sc.x0).lpNorm<Eigen::Infinity>() <= 0.01);
    missed += static_cast<int>(events.size() - before);
    CHECK(m.objects.size() + (events.size() - before) == clean.objects.size());
    for (const auto& o : m.objects) {
      const auto c = std::find_if(clean.objects.begin(), clean.objects.end(),
                                  [&](const auto& x) { return x.id == o.id; });
      REQUIRE(c != clean.objects.end());
      CHECK((o.position - c->position).norm() <= 0.05);
      CHECK(o.velocity == c->velocity);
      ++seen;
    }
  }
  CHECK(missed > 40);
  CHECK(seen > 200);
}

TEST_CASE("a faulty run is a function of its scenario and seed") {
  const Scenario sc =
      with(std::string(kGuard) + "\n[faults.invalid]\nrate = 0.05\n[faults.missed]\nrate = 0.05\n");
  const RunResult a = run("ssm", sc), b = run("ssm", sc);
  CHECK(same_rows(a, b));
  REQUIRE(a.events.size() == b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    CHECK(a.events[i].t == b.events[i].t);
    CHECK(a.events[i].kind == b.events[i].kind);
  }
  const RunResult c = run("ssm", rmpc::sim::reseeded(sc, 99));
  CHECK(count(c, RunEventKind::kInvalid) != count(a, RunEventKind::kInvalid));
}

TEST_CASE("the safety monitor stops a baseline fooled by old frames before it strikes") {
  // Every frame of paper.toml 10 s late, no guard: the baseline steers by where the objects were
  // and drives into one. The monitor grows each reachable set by the frames' age and stops it.
  // With the paper's prediction: a tracker knows a straight walker's velocity exactly, and so
  // where it is 10 s on.
  const std::string late =
      "\n[faults.late]\nrate = 1.0\nextra = 10.0\n[prediction]\nobjects = \"measured\"\n";
  const RunResult blind = run("ssm", with(late, "paper.toml"));
  CHECK(blind.summary.collisions > 0);
  CHECK(blind.summary.monitor_interventions == 0);
  const RunResult watched = run("ssm", with(late + std::string(kMonitor), "paper.toml"));
  CHECK(watched.summary.collisions == 0);
  CHECK(watched.summary.task_done);
  CHECK(watched.summary.monitor_interventions > 0);
  CHECK(watched.summary.monitor_interventions == count(watched, RunEventKind::kIntervention));
  for (const auto& e : watched.events)
    if (e.kind == RunEventKind::kIntervention) {
      CHECK(e.object >= 0);
      CHECK(static_cast<std::size_t>(e.object) < watched.object_count);
    }
  // Read back from the events file, with the objects they name.
  const auto dir = std::filesystem::temp_directory_path() / "rmpc_fault_injection_monitor";
  std::filesystem::create_directories(dir);
  rmpc::sim::write_run_csv(dir / "run.csv", watched);
  rmpc::sim::write_events_csv(dir / "run.events.csv", watched);
  RunResult back = rmpc::sim::read_run_csv(dir / "run.csv");
  rmpc::sim::read_events_csv(dir / "run.events.csv", back);
  CHECK(back.summary.monitor_interventions == watched.summary.monitor_interventions);
  std::filesystem::remove_all(dir);
}

TEST_CASE("with clean measurements and slow walkers, the monitor does not get in the way") {
  // With the paper's prediction. The monitor trusts no measured velocity: the tracked RMPC passes
  // closer to a walker than the monitor's reachable set allows, and the monitor slows it.
  const std::string paper = "\n[prediction]\nobjects = \"measured\"\n";
  for (const char* controller : {"ssm", "rmpc"}) {
    INFO(controller);
    const RunResult a = run(controller, with(paper)),
                    b = run(controller, with(paper + std::string(kMonitor)));
    CHECK(b.summary.monitor_interventions == 0);
    CHECK(same_rows(a, b));
  }
}

TEST_CASE("the events file is written beside the run and read back, or refused") {
  const Scenario sc = with(std::string(kGuard) + "\n[faults.invalid]\nrate = 0.1\n");
  const RunResult r = run("ssm", sc);
  const auto dir = std::filesystem::temp_directory_path() / "rmpc_fault_injection_test";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "run.csv";
  rmpc::sim::write_run_csv(csv, r);
  const auto events = rmpc::sim::events_csv_path(csv);
  CHECK(events == dir / "run.events.csv");
  rmpc::sim::write_events_csv(events, r);
  RunResult back = rmpc::sim::read_run_csv(csv);
  rmpc::sim::read_events_csv(events, back);
  REQUIRE(back.events.size() == r.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    CHECK(back.events[i].t == r.events[i].t);
    CHECK(back.events[i].object == r.events[i].object);
    CHECK(back.events[i].kind == r.events[i].kind);
    CHECK(back.events[i].cause == r.events[i].cause);
  }
  CHECK(back.summary.measurements_rejected == r.summary.measurements_rejected);
  CHECK(back.summary.faults_injected == r.summary.faults_injected);

  const auto refused = [&](const std::string& text, const std::string& why) {
    std::ofstream(events, std::ios::trunc) << text;
    RunResult again = rmpc::sim::read_run_csv(csv);
    CHECK_THROWS_WITH(rmpc::sim::read_events_csv(events, again),
                      Catch::Contains(events.string()) && Catch::Contains(why));
  };
  refused("t,object,kind,cause\n", ":1: the header must be 't,object,event,cause'");
  refused("t,object,event,cause\n0.05,0,missed,-\n", ":2: column t: '0.05' is not a sample");
  refused("t,object,event,cause\n0.1,2,missed,-\n", ":2: column object: '2' is not an integer");
  refused("t,object,event,cause\n0.1,0,crash,-\n", ":2: column event: unknown event 'crash'");
  refused("t,object,event,cause\n0.1,0,rejected,bad\n",
          ":2: column cause: 'bad' is not a cause of a rejected event");
  refused("t,object,event,cause\n0.1,0,missed,stale\n",
          ":2: column cause: 'stale' where a missed event has none");
  refused("t,object,event,cause\n0.2,0,missed,-\n0.1,0,missed,-\n",
          ":3: column t: '0.1' goes back");
  refused("t,object,event,cause\n0.1,0,missed\n", ":2:");
  refused("t,object,event,cause\n0.1,0,missed,-", "");  // cut: no line end
  std::filesystem::remove_all(dir);
}

TEST_CASE("the event causes are the controllers' names") {
  for (auto k :
       {rmpc::control::GuardEventKind::kNonFinite, rmpc::control::GuardEventKind::kTooOld,
        rmpc::control::GuardEventKind::kImpossibleJump, rmpc::control::GuardEventKind::kStale}) {
    const auto causes = rmpc::sim::run_event_causes(RunEventKind::kRejected);
    CHECK(std::find(causes.begin(), causes.end(), rmpc::control::guard_event_name(k)) !=
          causes.end());
  }
  for (auto c : {StopCause::kObjectAtBase, StopCause::kCriticalRegion, StopCause::kObjectLost,
                 StopCause::kNeverValid}) {
    const auto causes = rmpc::sim::run_event_causes(RunEventKind::kStop);
    CHECK(std::find(causes.begin(), causes.end(), rmpc::control::stop_cause_name(c)) !=
          causes.end());
  }
  for (auto c :
       {FallbackCause::kSolveFailed, FallbackCause::kOverTime, FallbackCause::kOverIterations,
        FallbackCause::kInjected, FallbackCause::kInjectedSlow}) {
    const auto causes = rmpc::sim::run_event_causes(RunEventKind::kFallback);
    CHECK(std::find(causes.begin(), causes.end(), rmpc::control::fallback_cause_name(c)) !=
          causes.end());
  }
}
