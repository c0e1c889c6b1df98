#include "rmpc/sim/simulator.h"

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/sim/arm_clearance.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_summary.h"
#include "rmpc/sim/summary_table.h"
#include "scratch_dir.h"

using rmpc::control::Command;
using rmpc::control::Measurement;
using rmpc::control::Mode;
using rmpc::sim::Cylinder;
using rmpc::sim::RunResult;
using rmpc::sim::Scenario;
using rmpc::sim::Simulator;
using Joints = rmpc::model::Joints<double>;

namespace {

const std::filesystem::path kSource(RMPC_SOURCE_DIR);

// A scenario without objects on the default arm: the tests add what they need.
Scenario bare(double max_time = 5.0) {
  Scenario s;
  s.name = "test";
  s.arm = rmpc::config::load_arm_config(kSource / "examples" / "arms" / "default-arm.toml");
  s.detection_radius = 8.0;
  s.sensor.seed = 1;
  s.sensor.delay_min = 0.0;
  s.sensor.delay_max = 0.1;
  s.link_radius = 0.1;
  s.max_time = max_time;
  s.substeps = 10;
  s.x0 = Joints(-0.3, 0.2, 0.5, 0.0);
  return s;
}

// Holds given rates with a given mode; done after `steps` samples (never when negative). It
// records what it was shown.
class ConstantRates final : public rmpc::control::Controller {
 public:
  explicit ConstantRates(Joints u, int steps = -1, Mode mode = Mode::kNominal)
      : u_(std::move(u)), steps_(steps), mode_(mode) {}
  std::string_view name() const override { return "constant"; }
  Command step(const Measurement& m) override {
    seen_t.push_back(m.t);
    seen_x.push_back(m.x);
    seen_objects.push_back(static_cast<int>(m.objects.size()));
    ++count_;
    Command c;
    c.u = u_;
    c.mode = mode_;
    c.solved = mode_ == Mode::kRmpc;
    c.solve_ms = static_cast<double>(count_);  // 1, 2, 3, ... ms
    c.iterations = count_;
    c.fallback = count_ % 10 == 0;
    return c;
  }
  int cycles_done() const override { return count_ / 10; }
  bool task_done() const override { return steps_ >= 0 && count_ >= steps_; }

  std::vector<double> seen_t;
  std::vector<Joints> seen_x;
  std::vector<int> seen_objects;

 private:
  Joints u_;
  int steps_;
  Mode mode_;
  int count_ = 0;
};

// An object walking along a line from `from` at `speed`, in direction `dir`.
Cylinder walker(int id, const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double speed,
                double radius, double height) {
  Cylinder c;
  c.id = id;
  c.p0 = from;
  c.v = speed * dir.normalized();
  c.radius = radius;
  c.height = height;
  return c;
}

}  // namespace

TEST_CASE("the loop integrates held rates exactly and records every sample") {
  const Scenario s = bare(3.0);
  const Joints u(0.1, -0.2, 0.05, 0.3);
  ConstantRates c(u, 20);
  const RunResult r = Simulator(s).run(c);
  REQUIRE(r.samples.size() == 20);
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto& sample = r.samples[k];
    CHECK(sample.t == Approx(0.1 * static_cast<double>(k)).margin(1e-12));
    CHECK((sample.x - (s.x0 + 0.1 * static_cast<double>(k) * u)).norm() < 1e-12);
    CHECK(sample.u == u);
    CHECK((sample.p4 - rmpc::model::end_effector(s.arm.links, sample.x)).norm() < 1e-12);
    CHECK(std::isinf(sample.clearance));  // no objects
    CHECK(c.seen_x[k] == sample.x);       // the controller sees the joints exactly
    CHECK(c.seen_t[k] == sample.t);
  }
  CHECK((r.x_final - (s.x0 + 2.0 * u)).norm() < 1e-12);
  CHECK(r.summary.task_done);
  CHECK(r.summary.completion_time == Approx(2.0));
  CHECK(r.summary.cycles_done == 2);
  CHECK(r.summary.samples == 20);
  CHECK(r.summary.rate_bound_violations == 0);
  CHECK(r.summary.joint_bound_violations == 0);
  CHECK(r.summary.collisions == 0);
  CHECK(std::isinf(r.summary.min_clearance));
  CHECK(r.summary.fallbacks == 2);
  CHECK(r.summary.real_time_factor > 0.0);
}

TEST_CASE("the run stops at max_time when the task is never done") {
  const Scenario s = bare(2.5);
  ConstantRates c(Joints::Zero());
  const RunResult r = Simulator(s).run(c);
  CHECK(r.samples.size() == 25);
  CHECK(!r.summary.task_done);
  CHECK(std::isnan(r.summary.completion_time));
  CHECK(r.t_final == Approx(2.5));
  CHECK(r.summary.simulated_time == Approx(2.5));
  CHECK(r.summary.time_stopped == 0.0);
  CHECK(r.samples.capacity() == 25);  // reserved once, never grown
}

TEST_CASE("a stationary arm hit by an object walking into it: one collision episode") {
  Scenario s = bare(12.0);
  // P2 of the arm is at about (0.74, 0, 2.39); an object walks at it along the x axis.
  s.objects.push_back(walker(0, {6.0, 0.0}, {-1.0, 0.0}, 0.5, 0.3, 3.0));
  ConstantRates c(Joints::Zero());
  const RunResult r = Simulator(s).run(c);
  // The arm stands still: the object walked into it, which the summary tells apart.
  CHECK(r.summary.collisions == 0);
  REQUIRE(r.summary.struck_while_stopped == 1);
  REQUIRE(r.collisions.size() == 1);
  CHECK(r.collisions[0].arm_stopped);
  CHECK(r.collisions[0].object_id == 0);
  CHECK(r.summary.min_clearance <= 0.0);
  CHECK(r.collisions[0].deepest == Approx(-0.1));  // it walks through the links

  // Contact begins when the clearance of the resting arm to the object first reaches 0.
  const rmpc::sim::ArmClearance arm(s.arm.links, s.link_radius);
  double t_contact = 0.0;
  while (arm.clearance(s.x0, s.objects[0], t_contact) > 0.0) t_contact += 0.001;
  CHECK(r.collisions[0].t_begin == Approx(t_contact).margin(0.011));  // substeps of 0.01 s
  CHECK(r.collisions[0].t_end > r.collisions[0].t_begin + 1.0);

  // The controller saw the object once inside the detection circle (it starts inside).
  CHECK(c.seen_objects.front() == 1);
  // The recorded truth.
  CHECK(r.object(0, 0).present);
  CHECK(r.object(10, 0).position.x() == Approx(5.5));
  CHECK(r.object(10, 0).height == 3.0);
}

TEST_CASE("contact between two samples is found by the sub-steps, missed without them") {
  Scenario s = bare(1.0);
  // A fast, thin object crossing link 1 between the samples at 0.5 s and 0.6 s: at both it is
  // 1 m to either side of the arm's plane.
  const Joints x0(0.0, 1.0, 0.5, 0.0);  // link 1 upright at the origin
  // It passes 0.15 m from link 1's axis (contact: 0.15 < 0.1 + 0.1) when y = 0 at t = 0.55 s.
  s.objects.push_back(walker(0, {0.15, -11.0}, {0.0, 1.0}, 20.0, 0.1, 3.0));
  ConstantRates stay(Joints::Zero());
  const RunResult fine = Simulator(s).run(stay, x0);
  const rmpc::sim::ArmClearance arm(s.arm.links, s.link_radius);
  for (const auto& sample : fine.samples)  // at the sample points alone, no contact
    CHECK(arm.clearance(x0, s.objects[0], sample.t) > 0.0);
  // It passes through the column about the base that the arm can never leave: unavoidable,
  // counted apart from a stopped arm struck where it could have moved away.
  CHECK(fine.summary.unavoidable_contacts == 1);
  CHECK(fine.summary.struck_while_stopped == 0);
  CHECK(fine.collisions.at(0).unavoidable);
  CHECK(fine.summary.min_clearance <= 0.0);

  s.substeps = 1;  // only the two ends of each interval
  ConstantRates stay_again(Joints::Zero());
  const RunResult coarse = Simulator(s).run(stay_again, x0);
  CHECK(coarse.summary.unavoidable_contacts == 0);
  CHECK(coarse.summary.min_clearance > 0.0);
}

TEST_CASE("a moving arm sweeping through a standing object") {
  Scenario s = bare(3.0);
  Cylinder post = walker(0, {3.0, 1.5}, {1.0, 0.0}, 0.0, 0.2, 5.0);
  s.objects.push_back(post);
  // Rotating the base sweeps the arm (at radius ~3.3 m) through the post at about 0.46 rad.
  ConstantRates c(Joints(0.0, 0.0, 0.0, 0.5), 20);
  const Joints x0(-0.3, 0.2, 0.5, 0.0);
  const RunResult r = Simulator(s).run(c, x0);
  CHECK(r.summary.collisions == 1);
  CHECK(r.collisions[0].t_begin > 0.3);
  CHECK(r.collisions[0].t_begin < 1.0);
}

TEST_CASE("rates and joints outside their bounds are applied and counted") {
  const Scenario s = bare(1.0);
  ConstantRates c(Joints(0.0, 0.0, 0.0, 2.0), 10);  // theta' bound is 1 rad/s
  const Joints x0(-0.3, 0.2, 0.5, 2.5);
  const RunResult r = Simulator(s).run(c, x0);
  CHECK(r.summary.rate_bound_violations == 10);
  CHECK(r.x_final[3] == Approx(4.5));  // not clamped
  // theta passes pi after 0.33 s: the states at 0.4 .. 1.0 s are outside its bounds.
  CHECK(r.summary.joint_bound_violations == 7);
}

TEST_CASE("states below the workspace floor are counted") {
  const Scenario s = bare(3.0);
  // Tilting L1 and lowering L2 take P3 from 2.8 m to below the floor (z_min 0.2 m) by 2 s.
  ConstantRates c(Joints(-0.3, -0.6, 0.0, 0.0), 30);
  const Joints x0(-0.3, 0.2, 0.5, 0.0);
  const RunResult r = Simulator(s).run(c, x0);
  int below = 0;
  double least = std::numeric_limits<double>::infinity();
  auto count = [&](const Joints& x) {
    const auto p = rmpc::model::arm_points(s.arm.links, x);
    const double h = std::min(p.p3.z(), p.p4.z()) - s.arm.z_min;
    least = std::min(least, h);
    below += h < -rmpc::sim::kFloorTolerance ? 1 : 0;
  };
  for (const auto& sample : r.samples) count(sample.x);
  count(r.x_final);
  CHECK(below > 5);
  CHECK(r.summary.floor_violations == below);
  CHECK(r.summary.min_floor_height == Approx(least));
  CHECK(least < -0.3);

  // A still arm above the floor: its height, nothing counted.
  ConstantRates still(Joints::Zero(), 10);
  const RunResult kept = Simulator(s).run(still, x0);
  CHECK(kept.summary.floor_violations == 0);
  CHECK(kept.summary.min_floor_height > 1.0);
}

TEST_CASE("modes and solve times are summarised") {
  const Scenario s = bare(2.0);
  ConstantRates rmpc(Joints::Zero(), 100, Mode::kRmpc);
  const RunResult r = Simulator(s).run(rmpc);
  CHECK(r.summary.time_rmpc == Approx(2.0));
  CHECK(r.summary.solves == 20);
  CHECK(r.summary.solve_ms_median == Approx(10.5));
  CHECK(r.summary.solve_ms_p99 == 20.0);
  CHECK(r.summary.solve_ms_max == 20.0);

  ConstantRates stop(Joints::Zero(), 100, Mode::kStopped);
  const RunResult r2 = Simulator(s).run(stop);
  CHECK(r2.summary.time_stopped == Approx(2.0));
  CHECK(r2.summary.solves == 0);
  CHECK(r2.summary.solve_ms_max == 0.0);
}

TEST_CASE("runs are repeatable") {
  Scenario s = bare(4.0);
  s.objects.push_back(walker(0, {6.0, 2.0}, {-1.0, -0.2}, 1.0, 0.3, 3.0));
  const Simulator sim(s);
  ConstantRates a(Joints(0.05, 0.0, 0.0, 0.2)), b(Joints(0.05, 0.0, 0.0, 0.2));
  const RunResult ra = sim.run(a), rb = sim.run(b);
  REQUIRE(ra.samples.size() == rb.samples.size());
  for (std::size_t k = 0; k < ra.samples.size(); ++k)
    CHECK(ra.samples[k].clearance == rb.samples[k].clearance);
  CHECK(a.seen_objects == b.seen_objects);
}

TEST_CASE("P4's jerk and vertical reversals") {
  const double dt = 0.1;
  std::vector<Eigen::Vector3d> cubic, wave, flat;
  for (int k = 0; k < 50; ++k) {
    const double t = k * dt;
    cubic.emplace_back(t * t * t, 0.0, 0.0);                       // jerk 6
    wave.emplace_back(0.0, 0.0, std::sin(std::numbers::pi * t));   // turns at 0.5, 1.5, ..., 4.5 s
    flat.emplace_back(0.0, 0.0, 0.0005 * ((k % 2) ? 1.0 : -1.0));  // 0.01 m/s jitter
  }
  CHECK(rmpc::sim::rms_jerk(cubic, dt) == Approx(6.0));
  CHECK(rmpc::sim::rms_jerk(std::vector<Eigen::Vector3d>(3), dt) == 0.0);
  CHECK(rmpc::sim::vertical_reversals(wave, dt) == 5);
  CHECK(rmpc::sim::vertical_reversals(flat, dt) == 0);
  CHECK(rmpc::sim::vertical_reversals(flat, dt, 0.005) == 48);
}

TEST_CASE("the CSV has a first line, a header and one row per sample") {
  Scenario s = bare(1.0);
  s.objects.push_back(walker(0, {6.0, 2.0}, {-1.0, 0.0}, 1.0, 0.3, 3.0));
  s.objects.push_back(walker(1, {4.0, -2.0}, {0.0, 1.0}, 1.0, 0.3, 2.0));
  s.objects[1].t_start = 0.5;
  ConstantRates c(Joints(0.1, 0.0, 0.0, 0.1));
  RunResult r = Simulator(s).run(c);
  r.controller = "ssm";  // the reader knows rmpc's controllers only
  const auto path = rmpc_test::scratch_dir("simulator_test", "csv") / "run.csv";
  rmpc::sim::write_run_csv(path, r);
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  REQUIRE(lines.size() == r.samples.size() + 2);
  CHECK(lines[0] ==
        "# rmpc run: controller=ssm; scenario=test; arm=default-arm; "
        "arm_fingerprint=" +
            rmpc::config::arm_fingerprint(s.arm) + "; dt=0.1; link_radius=0.1; seed=1" +
            fmt::format("; samples={}; done={}; cycles={}; min_clearance={}; collisions={}; "
                        "struck_while_stopped={}; unavoidable={}; prediction_misses={}; "
                        "predictions_checked={}; unfinished=time ran out",
                        r.samples.size(), r.summary.task_done ? 1 : 0, r.summary.cycles_done,
                        r.summary.min_clearance, r.summary.collisions,
                        r.summary.struck_while_stopped, r.summary.unavoidable_contacts,
                        r.summary.prediction_misses, r.summary.predictions_checked));
  CHECK(lines[1] ==
        "t,alpha,beta,gamma,theta,u_alpha,u_beta,u_gamma,u_theta,mode,fallback,solve_ms,"
        "iterations,p4x,p4y,p4z,clearance,obj0_x,obj0_y,obj0_h,obj0_present,obj1_x,obj1_y,obj1_h,"
        "obj1_present");
  CHECK(lines[1] == rmpc::sim::run_csv_header(2));
  const auto columns = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  for (std::size_t i = 1; i < lines.size(); ++i) CHECK(columns(lines[i]) == 25);
  CHECK(lines[2].rfind("0,-0.3,0.2,0.5,0,0.1,0,0,0.1,nominal,0,1,1,", 0) == 0);
  const auto ends_with = [](const std::string& l, const std::string& end) {
    return l.size() >= end.size() && l.compare(l.size() - end.size(), end.size(), end) == 0;
  };
  CHECK(ends_with(lines[2], ",6,2,3,1,4,-2.5,2,0"));  // object 1 not yet present
  CHECK(ends_with(lines.back(), ",1"));

  SECTION("it reads back exactly") {
    const RunResult back = rmpc::sim::read_run_csv(path);
    CHECK(back.controller == "ssm");
    CHECK(back.scenario == "test");
    CHECK(back.arm == "default-arm");
    CHECK(back.arm_fingerprint == r.arm_fingerprint);
    CHECK(back.dt == r.dt);
    CHECK(back.link_radius == r.link_radius);
    CHECK(back.seed == r.seed);
    CHECK(back.seed == s.random.seed);
    CHECK(back.summary.task_done == r.summary.task_done);
    CHECK(back.summary.cycles_done == r.summary.cycles_done);
    CHECK(back.summary.min_clearance == r.summary.min_clearance);
    CHECK(back.summary.collisions == r.summary.collisions);
    CHECK(back.summary.struck_while_stopped == r.summary.struck_while_stopped);
    CHECK(back.summary.simulated_time == r.summary.simulated_time);
    REQUIRE(back.samples.size() == r.samples.size());
    REQUIRE(back.object_count == 2);
    for (std::size_t k = 0; k < r.samples.size(); ++k) {
      CHECK(back.samples[k].t == r.samples[k].t);
      CHECK(back.samples[k].x == r.samples[k].x);
      CHECK(back.samples[k].u == r.samples[k].u);
      CHECK(back.samples[k].mode == r.samples[k].mode);
      CHECK(back.samples[k].p4 == r.samples[k].p4);
      CHECK(back.samples[k].clearance == r.samples[k].clearance);
      for (std::size_t i = 0; i < 2; ++i) {
        CHECK(back.object(k, i).position == r.object(k, i).position);
        CHECK(back.object(k, i).present == r.object(k, i).present);
      }
    }
  }
  SECTION("bad files are named with their line") {
    const auto bad = rmpc_test::scratch_dir("simulator_test", "bad") / "bad.csv";
    const auto write = [&](const std::vector<std::string>& ls) {
      std::ofstream o(bad);
      for (const auto& l : ls) o << l << "\n";
    };
    write({lines[1], lines[2]});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad),
                      Catch::Contains("bad.csv:1: the first line must"));
    write({lines[0]});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad), Catch::Contains("truncated: no header"));
    write({lines[0], lines[1]});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad), Catch::Contains("no samples"));
    write({lines[0], lines[1], lines[2].substr(0, 20)});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad),
                      Catch::Contains(":3: ") && Catch::Contains("truncated?"));
    std::string unknown_mode = lines[2];
    unknown_mode.replace(unknown_mode.find("nominal"), 7, "dancing");
    write({lines[0], lines[1], unknown_mode});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad), Catch::Contains("unknown mode 'dancing'"));
    std::string renamed = lines[1];
    renamed.replace(renamed.find("p4z"), 3, "p4w");
    write({lines[0], renamed, lines[2]});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad), Catch::Contains("column 16 is 'p4w'"));
    write({"# rmpc run: controller=ssm; scenario=y", lines[1], lines[2]});
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad), Catch::Contains("the first line has no arm"));
    std::filesystem::remove(bad);
    CHECK_THROWS_WITH(rmpc::sim::read_run_csv(bad), Catch::Contains("cannot open"));
  }
  std::filesystem::remove(path);

  CHECK_THROWS_WITH(rmpc::sim::write_run_csv(kSource / "no" / "such" / "dir.csv", r),
                    Catch::Contains("cannot open for writing"));
}

TEST_CASE("summaries print as aligned tables") {
  Scenario s = bare(1.0);
  ConstantRates a(Joints::Zero(), 5), b(Joints::Zero());
  const RunResult ra = Simulator(s).run(a), rb = Simulator(s).run(b);
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  rmpc::sim::print_summary(f, ra.summary, "first");
  rmpc::sim::print_summary_pair(f, ra.summary, "first", rb.summary, "second");
  std::rewind(f);
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f) != nullptr) text += buf;
  std::fclose(f);
  INFO(text);
  CHECK(text.find("completion time          0.50 s") != std::string::npos);
  CHECK(text.find("not done") != std::string::npos);  // the second never finishes
  CHECK(text.find("min whole-arm clearance") != std::string::npos);
  CHECK(text.find("second") != std::string::npos);
  // Every row of the pair has the same length (right-aligned columns).
  std::istringstream lines(text.substr(text.find('\n', text.find("real-time factor")) + 1));
  std::string l;
  std::size_t width = 0;
  while (std::getline(lines, l)) {
    if (width == 0) width = l.size();
    CHECK(l.size() == width);
  }
}
