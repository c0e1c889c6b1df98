// rmpc::validate: CVODE against closed forms, the observed orders of Euler and RK4, the
// inter-sample check, the CVODES Jacobian check, and bad input.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/arm_clearance.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_matches.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"
#include "rmpc/validate/accuracy_sweep.h"
#include "rmpc/validate/run_validation.h"
#include "scenario_with_objects.h"
#include "scratch_dir.h"

using rmpc::model::ActuatorModel;
using rmpc::model::Integrator;
using rmpc::validate::ActuatorFunctions;
using rmpc::validate::CvodeIntegrator;
using rmpc::validate::CvodeOptions;
using rmpc::validate::Joints;
using rmpc::validate::State;

namespace {

const std::filesystem::path kSource(RMPC_SOURCE_DIR);

rmpc::sim::Scenario paper() {
  return rmpc::sim::load_scenario(kSource / "examples" / "scenarios" / "paper.toml");
}

// A run of the scenario's arm, without objects, from given states and commands.
rmpc::sim::RunResult run_of(const rmpc::sim::Scenario& sc, const std::vector<Joints>& x,
                            const std::vector<Joints>& u) {
  rmpc::sim::RunResult r;
  r.controller = "ssm";
  r.scenario = sc.name;
  r.arm = sc.arm.name;
  r.arm_fingerprint = rmpc::config::arm_fingerprint(sc.arm);
  r.dt = sc.arm.dt;
  r.link_radius = sc.link_radius;
  for (std::size_t k = 0; k < x.size(); ++k) {
    rmpc::sim::Sample& s = r.samples.emplace_back();
    s.t = static_cast<double>(k) * r.dt;
    s.x = x[k];
    s.u = u[k];
    s.p4 = rmpc::model::end_effector(sc.arm.links, x[k]);
    s.clearance = INFINITY;
    for (const auto& c : sc.objects)
      r.objects.push_back({c.position(s.t), c.height, c.present(s.t)});
  }
  r.object_count = sc.objects.size();
  r.summary.min_clearance = INFINITY;  // no sample's clearance is finite
  return r;
}

}  // namespace

TEST_CASE("CVODE reproduces constant rates and the first-order lag in closed form") {
  const Joints u(0.3, -0.2, 0.5, 0.8);
  for (auto method : {CvodeOptions::Method::kBdf, CvodeOptions::Method::kAdams}) {
    CvodeOptions o;
    o.method = method;
    const ActuatorFunctions zoh(ActuatorModel::kZeroOrderHold, {});
    CvodeIntegrator cvode(zoh, o);
    const State x0 = zoh.at_rest(Joints(0.1, 0.2, -0.3, 0.4));
    const State x1 = cvode.sample(x0, u, 0.1);
    CHECK((x1 - (x0 + 0.1 * u)).lpNorm<Eigen::Infinity>() < 1e-10);

    rmpc::model::ActuatorParameters<double> p;
    p.tau = 0.07;
    const ActuatorFunctions lag(ActuatorModel::kFirstOrderLag, p);
    CvodeIntegrator lag_cvode(lag, o);
    State x = lag.at_rest(Joints(0.1, 0.2, -0.3, 0.4));
    x.tail<4>() = Joints(-0.1, 0.0, 0.2, 0.1);  // moving already
    const State start = x;
    double worst = 0.0;
    int points = 0;
    // q(t) = q0 + u t + (r0 - u) tau (1 - e^(-t/tau)), r(t) = u + (r0 - u) e^(-t/tau), at the
    // dense points (CVODE's interpolant) as well as at the end.
    const State end = lag_cvode.sample(x, u, 0.2, 8, [&](double t, const State& xt) {
      const double e = std::exp(-t / p.tau);
      const Joints r0 = start.tail<4>();
      const Joints q = start.head<4>() + u * t + (r0 - u) * p.tau * (1.0 - e);
      const Joints r = u + (r0 - u) * e;
      worst = std::max({worst, (xt.head<4>() - q).lpNorm<Eigen::Infinity>(),
                        (xt.tail<4>() - r).lpNorm<Eigen::Infinity>()});
      ++points;
    });
    CHECK(points == 8);
    CHECK(worst < 1e-8);
    CHECK(std::abs(end[4] - (u[0] + (start[4] - u[0]) * std::exp(-0.2 / p.tau))) < 1e-9);
  }
}

TEST_CASE("On the sweep Euler converges with order 1 and RK4 with order 4") {
  const auto sc = paper();
  rmpc::validate::SweepOptions o;
  o.sample_times = {0.05, 0.025};
  o.models = {ActuatorModel::kZeroOrderHold, ActuatorModel::kFirstOrderLag,
              ActuatorModel::kSecondOrder};
  o.jacobian_points = 3;
  o.dense_points = 4;
  const auto rows = rmpc::validate::accuracy_sweep(sc.arm, sc.task, o);
  REQUIRE(rows.size() == 6);
  for (const auto& r : rows) {
    INFO(rmpc::model::actuator_name(r.model) << " dt " << r.dt);
    if (r.model == ActuatorModel::kZeroOrderHold) {
      // Exact under the hold: the plan, Euler and RK4 are the truth up to CVODE's tolerance.
      CHECK(r.plan_error < rmpc::validate::kExactBelow);
      CHECK(r.euler_error < rmpc::validate::kExactBelow);
      CHECK(r.rk4_error < rmpc::validate::kExactBelow);
      CHECK(std::isnan(r.euler_order));
    } else if (r.dt == 0.025) {
      CHECK(r.euler_order == Approx(1.0).margin(0.1));
      CHECK(r.rk4_order == Approx(4.0).margin(0.4));
      CHECK(r.plan_error > 0.1);  // the kinematic plan ignores the actuator: no convergence
    }
  }
}

TEST_CASE("The inter-sample check finds a violation between two samples that the samples miss") {
  auto sc = paper();
  sc.objects.clear();
  // alpha sweeps from -0.3 to 0.3 in one sample: P4 is highest at alpha = 0, halfway, by
  // L1 (1 - cos 0.3) = 0.112 m. The ceiling sits 0.05 m above the samples' height.
  const double dt = sc.arm.dt;
  Joints a = sc.x0, b = sc.x0;
  a[0] = -0.3;
  b[0] = 0.3;
  const double z_samples = rmpc::model::end_effector(sc.arm.links, a)[2];
  sc.arm.z_max = z_samples + 0.05;
  const Joints sweep = (b - a) / dt;
  const auto run = run_of(sc, {a, b, b}, {sweep, Joints::Zero(), Joints::Zero()});
  const auto report = rmpc::validate::validate_run(sc, run);
  const auto& ceiling = report.constraints[10];
  REQUIRE(ceiling.name == "ceiling");
  CHECK(ceiling.sampled_depth == 0.0);
  const double peak = sc.arm.links.l1 * (1.0 - std::cos(0.3)) - 0.05;
  CHECK(ceiling.continuous_depth == Approx(peak).margin(2e-3));  // 20 dense points
  CHECK(ceiling.missed_intervals == 1);
  CHECK(ceiling.episodes == 1);
  CHECK(ceiling.duration > 0.0);
  CHECK(ceiling.duration < dt);
  for (int i = 0; i < 10; ++i)
    CHECK(report.constraints[static_cast<std::size_t>(i)].continuous_depth == 0.0);
  CHECK(report.p4_error < 1e-9);  // Euler is exact under the hold
}

TEST_CASE("The replay's clearance is to the objects as they moved, at [faults] speed_factor") {
  rmpc::sim::Scenario sc = paper();
  sc.faults.any = true;
  sc.faults.speed_factor = 3.0;
  rmpc::control::SsmController ssm(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                   sc.ssm);
  const rmpc::sim::RunResult run = rmpc::sim::Simulator(sc).run(ssm);
  // The least clearance at the samples, from the truth the run recorded.
  const rmpc::sim::ArmClearance arm(sc.arm.links, sc.link_radius);
  double least = INFINITY;
  for (std::size_t k = 0; k < run.samples.size(); ++k)
    for (std::size_t i = 0; i < run.object_count; ++i)
      if (run.object(k, i).present)
        least =
            std::min(least, arm.clearance(rmpc::model::arm_points(sc.arm.links, run.samples[k].x),
                                          run.object(k, i).position, sc.objects[i].radius,
                                          sc.objects[i].height, INFINITY));
  REQUIRE(std::isfinite(least));
  rmpc::validate::ValidationOptions o;
  o.dense_points = 2;
  o.jacobian_points = 1;
  CHECK(rmpc::validate::validate_run(sc, run, o).sampled_clearance == Approx(least));
}

TEST_CASE("A reactive object's path is rebuilt from the run: the clearances agree") {
  // A visitor walking up to the arm and staying 0.4 m from its links, reacting sample by
  // sample: the validator knows its path only from the run's records.
  const auto sc =
      rmpc_test::scenario_with_objects(kSource / "examples" / "scenarios" / "short.toml",
                                       R"(
[[objects]]
position = [3.0, -5.0]
radius = 0.3
height = 1.8
start = 0.0
end = inf
[objects.motion]
model = "approach"
top_speed = 0.8
top_acceleration = 1.0
velocity = [0.0, 0.5]
distance = 0.4
)",
                                       "reactive.toml");
  rmpc::control::SsmController ssm(sc.arm, rmpc::control::NominalTrajectory(sc.arm, sc.task),
                                   rmpc::sim::ssm_parameters(sc));
  const auto run = rmpc::sim::Simulator(sc).run(ssm);
  const auto report = rmpc::validate::validate_run(sc, run);
  REQUIRE(std::isfinite(run.summary.min_clearance));
  REQUIRE(run.summary.min_clearance < 1.0);
  // The dense check (20 points per sample) and the simulator's sub-steps (10) see the same
  // path, so they agree to within what either grid can miss.
  CHECK(report.continuous_clearance == Approx(report.substep_clearance).margin(5e-3));
}

TEST_CASE("CVODES sensitivities check the discrete Jacobians") {
  rmpc::model::ActuatorParameters<double> p;
  p.tau = 0.1;
  const ActuatorFunctions lag(ActuatorModel::kFirstOrderLag, p);
  CvodeIntegrator cvode(lag, {});
  State x = lag.at_rest(Joints(0.1, 0.2, -0.3, 0.4));
  x.tail<4>() = Joints(0.2, -0.1, 0.0, 0.3);
  const Joints u(0.5, 0.1, -0.4, 0.2);
  const double dt = 0.05, e = std::exp(-dt / p.tau);

  // The flow's Jacobian in closed form: d q / d r0 = tau (1 - e), d q / d u = dt - tau (1 - e),
  // d r / d r0 = e, d r / d u = 1 - e, per joint.
  Eigen::MatrixXd s;
  cvode.sample(x, u, dt, s);
  Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(8, 12);
  for (int j = 0; j < 4; ++j) {
    exact(j, j) = 1.0;
    exact(j, 4 + j) = p.tau * (1.0 - e);
    exact(j, 8 + j) = dt - p.tau * (1.0 - e);
    exact(4 + j, 4 + j) = e;
    exact(4 + j, 8 + j) = 1.0 - e;
  }
  CHECK((s - exact).lpNorm<Eigen::Infinity>() < 1e-8);

  // Over one sample Euler's Jacobian is O(dt^2) from the flow's, RK4's O(dt^5): halving dt
  // divides the relative errors by about 4 and 32.
  const auto coarse = rmpc::validate::jacobian_check(lag, cvode, {x}, {u}, dt);
  const auto fine = rmpc::validate::jacobian_check(lag, cvode, {x}, {u}, dt / 2);
  CHECK(coarse.euler / fine.euler == Approx(4.0).margin(0.4));
  CHECK(coarse.rk4 / fine.rk4 == Approx(32.0).margin(4.0));

  // Under the hold the Euler step is the flow.
  const ActuatorFunctions zoh(ActuatorModel::kZeroOrderHold, p);
  CvodeIntegrator zoh_cvode(zoh, {});
  const auto exact_check = rmpc::validate::jacobian_check(
      zoh, zoh_cvode, {zoh.at_rest(Joints(0.1, 0.2, -0.3, 0.4))}, {u}, 0.1);
  CHECK(exact_check.euler < 1e-9);
  CHECK(exact_check.rk4 < 1e-9);
}

TEST_CASE("Bad input is refused with what is wrong") {
  const auto sc = paper();
  SECTION("a run of another arm, by its fingerprint") {
    auto run = run_of(sc, {sc.x0}, {Joints::Zero()});
    run.arm_fingerprint = "0123456789abcdef";
    const auto csv = rmpc_test::scratch_dir("validate_test") / "other_arm.csv";
    rmpc::sim::write_run_csv(csv, run);
    const auto back = rmpc::sim::read_run_csv(csv);
    std::filesystem::remove(csv);
    CHECK_THROWS_WITH(rmpc::sim::check_run_matches(sc, back),
                      Catch::Contains("fingerprint 0123456789abcdef") &&
                          Catch::Contains(rmpc::config::arm_fingerprint(sc.arm)));
  }
  SECTION("a run with another sample time") {
    auto run = run_of(sc, {sc.x0}, {Joints::Zero()});
    run.dt = 0.05;
    CHECK_THROWS_WITH(rmpc::sim::check_run_matches(sc, run), Catch::Contains("sample time 0.05"));
  }
  SECTION("a run of drawn objects: it is read with the objects of its seed") {
    const auto base = rmpc::sim::load_scenario(kSource / "examples" / "scenarios" / "random.toml");
    auto run = run_of(rmpc::sim::reseeded(base, 5), {base.x0}, {Joints::Zero()});
    run.seed = 5;
    CHECK_THROWS_WITH(rmpc::sim::check_run_matches(base, run),
                      Catch::Contains("drawn with seed 5, the scenario's with seed 7"));
    const auto drawn = rmpc::sim::scenario_of_run(base, run);
    CHECK(drawn.random.seed == 5);
    REQUIRE(drawn.objects.size() == base.objects.size());
    CHECK(drawn.objects[0].p0 != base.objects[0].p0);
    CHECK_NOTHROW(rmpc::sim::check_run_matches(drawn, run));
    run.seed.reset();  // a file from before seeds were written: read as it is
    CHECK(rmpc::sim::scenario_of_run(base, run).random.seed == 7);
  }
  SECTION("a run of another scenario") {
    auto run = run_of(sc, {sc.x0}, {Joints::Zero()});
    run.scenario = "short";
    CHECK_THROWS_WITH(rmpc::sim::check_run_matches(sc, run),
                      Catch::Contains("a run of scenario 'short', not of 'paper'"));
  }
  SECTION("a NaN command or state is refused before CVODE, with its time and the run's file") {
    auto run = run_of(sc, {sc.x0, sc.x0, sc.x0},
                      {Joints::Zero(), Joints(NAN, 0.0, 0.0, 0.0), Joints::Zero()});
    CHECK_THROWS_WITH(rmpc::validate::validate_run(sc, run),
                      Catch::StartsWith("the sample at t = " + fmt::format("{}", run.dt) +
                                        " s has a command that is not finite"));
    run.file = "runs/nan.csv";
    CHECK_THROWS_WITH(rmpc::validate::validate_run(sc, run),
                      Catch::StartsWith("runs/nan.csv: the sample at t = "));
    run.samples[1].u.setZero();
    run.samples[2].x[1] = INFINITY;
    CHECK_THROWS_WITH(rmpc::validate::validate_run(sc, run),
                      Catch::Contains("has a state or time that is not finite"));
    const ActuatorFunctions zoh(ActuatorModel::kZeroOrderHold, {});
    CvodeIntegrator cvode(zoh, {});
    State x = zoh.at_rest(sc.x0);
    CHECK_THROWS_WITH(cvode.sample(x, Joints(0.0, NAN, 0.0, 0.0), 0.1),
                      Catch::Contains("the command is not finite"));
    x[0] = NAN;
    CHECK_THROWS_WITH(cvode.sample(x, Joints::Zero(), 0.1),
                      Catch::Contains("the initial state is not finite"));
    CHECK_THROWS_WITH(cvode.sample(zoh.at_rest(sc.x0), Joints::Zero(), NAN),
                      Catch::Contains("the sample time nan s is not positive"));
  }
  SECTION("validate names the run file of a run of another scenario") {
    auto run = run_of(sc, {sc.x0}, {Joints::Zero()});
    run.scenario = "short";
    run.file = "runs/short.csv";
    CHECK_THROWS_WITH(rmpc::validate::validate_run(sc, run),
                      Catch::Contains("runs/short.csv: a run of scenario 'short', not of 'paper'"));
  }
  SECTION("a missing run file") {
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv("/nonexistent/run.csv"),
                      Catch::Contains("/nonexistent/run.csv"));
  }
  SECTION("actuator parameters and tolerances") {
    rmpc::model::ActuatorParameters<double> p;
    p.tau = 0.0;
    CHECK_THROWS_WITH(ActuatorFunctions(ActuatorModel::kFirstOrderLag, p), Catch::Contains("tau"));
    const ActuatorFunctions zoh(ActuatorModel::kZeroOrderHold, {});
    CvodeOptions o;
    o.rtol = -1.0;
    CHECK_THROWS_WITH(CvodeIntegrator(zoh, o), Catch::Contains("rtol -1"));
  }
  SECTION("sweep sample times") {
    rmpc::validate::SweepOptions o;
    o.sample_times = {0.05, 0.1};
    CHECK_THROWS_WITH(rmpc::validate::accuracy_sweep(sc.arm, sc.task, o),
                      Catch::Contains("decreasing"));
  }
}
