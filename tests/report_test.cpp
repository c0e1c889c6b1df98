// rmpc::report and `rmpc report`: runs read back and checked against their scenario, the JSON
// and the page they make, and bad input refused with the file named and no report left.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "replace_line.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/result_store.h"
#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/report/campaign_report.h"
#include "rmpc/report/html_report.h"
#include "rmpc/report/report_json.h"
#include "rmpc/report/report_run.h"
#include "rmpc/sim/plan_csv.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "scratch_dir.h"

using Catch::Matchers::Contains;
using rmpc::report::load_report_run;
using rmpc::report::ReportRun;
using rmpc::sim::RunResult;

namespace {

const std::filesystem::path kSource(RMPC_SOURCE_DIR);
const std::filesystem::path kScenarioFile = kSource / "examples" / "scenarios" / "short.toml";

std::filesystem::path work_dir(const std::string& name) {
  return rmpc_test::scratch_dir("report_test", name);
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// A run of the short scenario's arm: 30 samples with object 0 present, an RMPC plan at sample
// 10, and two contacts: one while moving (samples 20, 21), one standing still (25, 26).
RunResult synthetic_run(const rmpc::sim::Scenario& sc) {
  RunResult r;
  r.controller = "rmpc";
  r.scenario = sc.name;
  r.arm = sc.arm.name;
  r.arm_fingerprint = rmpc::config::arm_fingerprint(sc.arm);
  r.dt = sc.arm.dt;
  r.link_radius = sc.link_radius;
  r.object_count = sc.objects.size();
  for (int k = 0; k < 30; ++k) {
    rmpc::sim::Sample& s = r.samples.emplace_back();
    s.t = k * r.dt;
    s.x = sc.x0;
    s.x[3] += 0.01 * k;
    s.u = rmpc::model::Joints<double>(0, 0, 0, 0.1);
    s.mode = k >= 10 && k < 15 ? rmpc::control::Mode::kRmpc : rmpc::control::Mode::kNominal;
    s.solved = s.mode == rmpc::control::Mode::kRmpc;
    s.solve_ms = s.solved ? 5.0 + k : 0.0;
    s.iterations = s.solved ? 3 : 0;
    s.p4 = rmpc::model::end_effector(sc.arm.links, s.x);
    s.clearance = 1.0 - 0.01 * k;
    if (k == 20 || k == 21) s.clearance = -0.05;  // a contact while moving
    if (k == 25 || k == 26) {                     // an object walks into the standing arm
      s.u.setZero();
      s.clearance = -0.02;
    }
    for (std::size_t i = 0; i < r.object_count; ++i)
      r.objects.push_back({sc.objects[i].position(s.t), sc.objects[i].height, i == 0});
  }
  for (std::size_t k = 10; k < 15; ++k)  // a plan at each solve the run used
    r.plans.push_back({k, {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3.5)}});
  // The outcome, as the simulator would have counted it (the first line carries it).
  r.summary.task_done = true;
  r.summary.cycles_done = sc.task.cycles;
  r.summary.min_clearance = -0.05;
  r.summary.collisions = 1;
  r.summary.struck_while_stopped = 1;
  return r;
}

struct Fixture {
  rmpc::sim::Scenario sc = rmpc::sim::load_scenario(kScenarioFile);
  std::filesystem::path dir;
  std::filesystem::path csv;
  explicit Fixture(const std::string& name) : dir(work_dir(name)), csv(dir / "run.csv") {
    const RunResult r = synthetic_run(sc);
    rmpc::sim::write_run_csv(csv, r);
    rmpc::sim::write_plan_csv(rmpc::sim::plan_csv_path(csv), r);
  }
  // load_report_run's error for the run with line `line` replaced.
  std::string error_with_line(int line, const std::string& replacement) {
    write(csv, rmpc::testing::replace_line(read(csv), line, replacement));
    try {
      load_report_run(csv, sc);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
};

// Runs the rmpc binary; returns its exit code, with its stderr in `err`.
int rmpc_cli(const std::string& args, const std::filesystem::path& dir, std::string& err) {
  const std::filesystem::path log = dir / "stderr.txt";
  const int status = std::system(
      (std::string(RMPC_BINARY) + " " + args + " >/dev/null 2>" + log.string()).c_str());
  err = read(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A campaign of two families on the short scenario, and its runs as a store would hold them
// (made up: no run is simulated), seeds 3 and 4, both controllers.
const std::string kCampaignSpec =
    "name = \"tiny\"\nbase = \"" + kScenarioFile.string() +
    "\"\nfirst_seed = 3\nseeds = 2\ncontrollers = [\"rmpc\", \"ssm\"]\n"
    "[[families]]\nname = \"crossings\"\nkind = \"crossing\"\n"
    "count = [1, 2]\nstart = [0.0, 8.0]\nradius = [0.2, 0.4]\n"
    "height = [2.0, 4.5]\nspeed = [0.3, 1.0]\n"
    "miss_distance = [2.6, 4.5]\nstation_clearance = 0.0\n"
    "[[families]]\nname = \"at-transfer\"\nkind = \"phased\"\n"
    "count = [1, 2]\nradius = [0.2, 0.4]\nheight = [2.0, 4.5]\n"
    "speed = [0.3, 1.0]\nmiss_distance = [2.6, 4.0]\n"
    "phase = \"transfer\"\noffset = [-1.0, 2.0]\n";

std::vector<rmpc::campaign::RunRecord> campaign_records() {
  std::vector<rmpc::campaign::RunRecord> out;
  for (const char* controller : {"rmpc", "ssm"}) {  // the reference runs, with no objects
    rmpc::campaign::RunRecord& r = out.emplace_back();
    r.family = rmpc::campaign::kReferenceFamily;
    r.seed = 3;
    r.controller = controller;
    r.done = 1;
    r.completion_time = 15.0;
    r.min_clearance = std::numeric_limits<double>::infinity();
  }
  for (const char* family : {"at-transfer", "crossings"})
    for (std::int64_t seed : {3, 4})
      for (const char* controller : {"rmpc", "ssm"}) {
        rmpc::campaign::RunRecord& r = out.emplace_back();
        r.family = family;
        r.seed = seed;
        r.controller = controller;
        r.objects = 1;
        r.done = 1;
        r.completion_time =
            std::string(controller) == "rmpc" ? 16.0 + static_cast<double>(seed) : 20.0;
        r.min_clearance = 0.1 * static_cast<double>(seed);
        r.solves = std::string(controller) == "rmpc" ? 40 : 0;
        r.iterations_p99 = r.iterations_max = r.solves > 0 ? 10 + seed : 0;
      }
  return out;
}

}  // namespace

TEST_CASE("a run reads back with its plans, its outcome and the summary its samples give") {
  Fixture f("good");
  const ReportRun run = load_report_run(f.csv, f.sc);
  REQUIRE(run.run.samples.size() == 30);
  CHECK(run.plan_file == rmpc::sim::plan_csv_path(f.csv));
  REQUIRE(run.run.plans.size() == 5);
  CHECK(run.run.plans[0].sample == 10);
  CHECK(run.run.plans[0].p4.size() == 2);
  CHECK(run.run.summary.task_done);
  CHECK(run.run.summary.completion_time == Approx(3.0));
  CHECK(run.run.summary.cycles_done == f.sc.task.cycles);
  CHECK(run.run.summary.min_clearance == Approx(-0.05));
  CHECK(run.run.summary.collisions == 1);
  CHECK(run.run.summary.struck_while_stopped == 1);
  CHECK(run.run.summary.solves == 5);
  CHECK(run.run.summary.solve_ms_max == Approx(19.0));
  CHECK(run.run.summary.time_rmpc == Approx(0.5));

  const std::string json =
      rmpc::report::report_json(f.sc, std::span(&run, 1), {"t</script>", {}, 80.0});
  CHECK_THAT(json, Contains("\"controller\":\"rmpc\""));
  CHECK_THAT(json, Contains("\"title\":\"t\\u003c/script>\""));  // cannot end the script
  CHECK_THAT(json, Contains("\"solve_budget_ms\":80"));
  CHECK_THAT(json, Contains("\"solve_budget_iterations\":0"));  // a wall-clock budget only
  CHECK_THAT(json, Contains("\"plans\":{\"sample\":[10,11,12,13,14],\"p4\":[[[1,2,3],[1,2,3.5]],"));
  CHECK_THAT(json, Contains("\"closest\":[{\"object\":0,"));  // object 1 is never present

  rmpc::report::ReportAssets assets;
  assets.report_js = "let a = '</script>', b = '</SCRIPT>';";  // HTML ignores the case
  const std::string html = rmpc::report::html_report(assets, "a <b>", json);
  CHECK_THAT(html, Contains("<title>a &lt;b&gt;</title>"));
  CHECK_THAT(html, Contains("let a = '<\\/script>', b = '<\\/SCRIPT>';"));
  CHECK_THAT(html, Contains(json));
}

TEST_CASE("a run without a plan file has no plans") {
  Fixture f("no_plans");
  std::filesystem::remove(rmpc::sim::plan_csv_path(f.csv));
  const ReportRun run = load_report_run(f.csv, f.sc);
  CHECK(run.plan_file.empty());
  CHECK(run.run.plans.empty());
}

TEST_CASE("a run's fault events join the report: from its events file, or as simulated") {
  Fixture f("events");
  RunResult r = synthetic_run(f.sc);
  using rmpc::sim::RunEventKind;
  r.events = {{r.samples[5].t, -1, RunEventKind::kDropout, {}},
              {r.samples[6].t, 0, RunEventKind::kPredicted, {}},
              {r.samples[16].t, -1, RunEventKind::kStop, "object lost"},
              {r.samples[17].t, 0, RunEventKind::kRejected, "non-finite"}};
  const std::filesystem::path events = rmpc::sim::events_csv_path(f.csv);
  rmpc::sim::write_events_csv(events, r);
  const ReportRun run = load_report_run(f.csv, f.sc);
  CHECK(run.events_file == events);
  REQUIRE(run.run.events.size() == 4);
  CHECK(run.run.events[2].cause == "object lost");
  const std::string kinds =
      "\"kind\":[\"dropout\",\"predicted\",\"stop\",\"rejected\"],"
      "\"cause\":[\"\",\"\",\"object lost\",\"non-finite\"]}";
  const std::string json = rmpc::report::report_json(f.sc, std::span(&run, 1), {});
  CHECK_THAT(json, Contains("\"events_file\":\"" + events.string() + "\""));
  CHECK_THAT(json, Contains("\"object\":[-1,0,-1,0],\"kind\""));
  CHECK_THAT(json, Contains(kinds));
  // A report made from a fresh simulation: the events in memory, no file.
  ReportRun fresh;
  fresh.run = r;
  const std::string fresh_json = rmpc::report::report_json(f.sc, std::span(&fresh, 1), {});
  CHECK_THAT(fresh_json, Contains("\"events_file\":\"\""));
  CHECK_THAT(fresh_json, Contains(kinds));
  // Without the file, none; a bad one is refused at its line.
  std::filesystem::remove(events);
  const ReportRun none = load_report_run(f.csv, f.sc);
  CHECK(none.events_file.empty());
  CHECK(none.run.events.empty());
  write(events, "t,object,event,cause\n0.5,-1,meteor,-\n");
  CHECK_THROWS_WITH(load_report_run(f.csv, f.sc),
                    Contains(events.string() + ":2") && Contains("meteor"));
}

TEST_CASE("bad runs are refused with the file named") {
  SECTION("missing") {
    const rmpc::sim::Scenario sc = rmpc::sim::load_scenario(kScenarioFile);
    CHECK_THROWS_WITH(load_report_run("/nonexistent/run.csv", sc),
                      Contains("/nonexistent/run.csv: cannot open"));
  }
  SECTION("truncated in a row") {
    Fixture f("truncated");
    const std::string text = read(f.csv);
    write(f.csv, text.substr(0, text.size() / 2));
    CHECK_THROWS_WITH(load_report_run(f.csv, f.sc),
                      Contains(f.csv.string() + ":") && Contains("truncated"));
  }
  SECTION("made for another arm") {
    Fixture f("other_arm");
    const std::string e =
        f.error_with_line(1,
                          "# rmpc run: controller=rmpc; scenario=short; arm=big-arm; "
                          "arm_fingerprint=0123456789abcdef; dt=0.1; link_radius=0.1; "
                          "samples=30; done=1; cycles=3; min_clearance=-0.05; collisions=1; "
                          "struck_while_stopped=1");
    CHECK_THAT(e, Contains(f.csv.string()) && Contains("arm 'big-arm'") &&
                      Contains("the scenario's arm is 'default-arm'"));
  }
  SECTION("made for another scenario") {
    Fixture f("other_scenario");
    const std::string e = f.error_with_line(
        1, "# rmpc run: controller=rmpc; scenario=paper; arm=default-arm; arm_fingerprint=" +
               rmpc::config::arm_fingerprint(f.sc.arm) +
               "; dt=0.1; link_radius=0.1; samples=30; done=1; cycles=3; min_clearance=-0.05; "
               "collisions=1; struck_while_stopped=1");
    CHECK_THAT(e, Contains(f.csv.string() + ": a run of scenario 'paper', not of 'short'"));
  }
  SECTION("a column missing") {
    Fixture f("no_column");
    const std::string header = rmpc::sim::run_csv_header(2);
    const std::string e = f.error_with_line(2, header.substr(0, header.find(",clearance")) +
                                                   header.substr(header.find(",clearance") + 10));
    CHECK_THAT(e, Contains(f.csv.string() + ":2:"));
  }
  SECTION("another number of objects") {
    Fixture f("objects");
    std::string text = read(f.csv);
    // Drop object 1's columns from every line but the first.
    std::istringstream in(text);
    std::string line, out;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n > 1)
        for (int c = 0; c < 4; ++c) line.erase(line.rfind(','));
      out += line + "\n";
    }
    write(f.csv, out);
    CHECK_THROWS_WITH(
        load_report_run(f.csv, f.sc),
        Contains(f.csv.string() + ": the run has 1 objects, the scenario 'short' has 2"));
  }
  SECTION("a bad plan file") {
    Fixture f("bad_plan");
    const std::filesystem::path plan = rmpc::sim::plan_csv_path(f.csv);
    write(plan, "t,step,p4x,p4y,p4z\n1.05,1,0,0,1\n");
    CHECK_THROWS_WITH(load_report_run(f.csv, f.sc),
                      Contains(plan.string() + ":2: column t: '1.05' is not a sample of the run"));
    write(plan, "t,step,p4x,p4y\n");
    CHECK_THROWS_WITH(load_report_run(f.csv, f.sc),
                      Contains(plan.string() + ":1: no column 'p4z'"));
  }
}

TEST_CASE("the validator's dense trajectory joins its run, by column name, and lands in the JSON") {
  Fixture f("dense");
  ReportRun run = load_report_run(f.csv, f.sc);
  const auto dense = f.dir / "dense.csv";
  write(dense, "t,q0,p4z,p4x,clearance\n0,0,2.5,1,0.9\n0.05,0,2.6,1,inf\n2.9,0,2.7,1,0.3\n");
  rmpc::report::load_dense_trajectory(dense, run);
  CHECK(run.dense_file == dense);
  CHECK(run.dense_t == std::vector<double>{0.0, 0.05, 2.9});
  CHECK(run.dense_p4z == std::vector<double>{2.5, 2.6, 2.7});
  CHECK(run.dense_clearance[0] == 0.9);
  CHECK(std::isinf(run.dense_clearance[1]));
  rmpc::report::ReportOptions options;
  const std::string json = rmpc::report::report_json(f.sc, std::span(&run, 1), options);
  CHECK_THAT(json, Contains("\"dense\":{\"file\":"));

  write(dense, "t,p4z\n0,1\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run),
                    Contains("dense.csv:1: no column 'clearance'"));
  write(dense, "t,p4z,clearance\n0,1,x\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run),
                    Contains("dense.csv:2: column clearance: 'x' is not a number"));
  write(dense, "t,p4z,clearance\n0,1\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run), Contains("truncated?"));
  write(dense, "t,p4z,clearance\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run), Contains("no points"));
  write(dense, "t,p4z,clearance\n0,1,1\n40,1,1\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run),
                    Contains("the dense file of another run?"));
  write(dense, "t,p4z,clearance\n0,1,1\n0.5,1,1\n0.5,1,1\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run),
                    Contains("dense.csv:4: column t: 0.5 s does not follow 0.5 s"));
  write(dense, "t,p4z,clearance\n0,1,nan\n");
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(dense, run),
                    Contains("dense.csv:2: column clearance: 'nan' is not a finite number"));
  CHECK_THROWS_WITH(rmpc::report::load_dense_trajectory(f.dir / "none.csv", run),
                    Contains("none.csv: cannot open"));
}

TEST_CASE("rmpc report refuses bad input with exit code 1 and writes no report") {
  Fixture f("cli");
  const std::filesystem::path out = f.dir / "report.html";
  const std::string base = "report --scenario " + kScenarioFile.string() + " --out " + out.string();
  std::string err;
  REQUIRE(rmpc_cli(base + " --run " + f.csv.string(), f.dir, err) == 0);
  REQUIRE(std::filesystem::exists(out));
  std::filesystem::remove(out);

  write(f.dir / "bad.csv", read(f.csv).substr(0, 400));
  CHECK(rmpc_cli(base + " --run " + f.csv.string() + " --run " + (f.dir / "bad.csv").string(),
                 f.dir, err) == 1);
  CHECK_THAT(err, Contains((f.dir / "bad.csv").string()));
  CHECK_FALSE(std::filesystem::exists(out));

  CHECK(rmpc_cli(base + " --run " + (f.dir / "none.csv").string(), f.dir, err) == 1);
  CHECK_THAT(err, Contains((f.dir / "none.csv").string() + ": cannot open"));
  CHECK_FALSE(std::filesystem::exists(out));

  CHECK(rmpc_cli("report --scenario " + kScenarioFile.string() + " --run " + f.csv.string(), f.dir,
                 err) == 2);
  CHECK_THAT(err, Contains("--out is required"));
}

TEST_CASE("a campaign's page has each family, each run's replay commands and nothing fetched") {
  const auto spec =
      rmpc::campaign::parse_campaign_spec(kCampaignSpec, "/campaigns/tiny.toml", "/campaigns");
  const auto records = campaign_records();
  rmpc::report::CampaignReportOptions options;
  options.title = "campaign tiny";
  options.store_file = "tiny.sqlite";
  options.spec_file = "/campaigns/my spec.toml";  // quoted for the shell
  const std::string json = rmpc::report::campaign_report_json(spec, records, options);
  for (const char* family : {"\"crossings\"", "\"at-transfer\""})
    CHECK_THAT(json, Contains(family));
  // The statistics per family and controller, with the paired ratio: (16 + seed) / 20.
  CHECK_THAT(json, Contains("\"family\":\"crossings\",\"controller\":\"rmpc\",\"runs\":2"));
  CHECK_THAT(json, Contains("\"ratio\":{\"n\":2,\"median\":0.975,\"p90\":1,\"worst\":1}"));
  CHECK_THAT(json, Contains("\"ratio\":0.95,"));  // seed 3's run
  // The time lost to the objects: against the reference run, 15 s.
  CHECK_THAT(json, Contains("\"lost\":{\"n\":2,\"median\":4.5,\"p90\":5,\"worst\":5}"));
  CHECK_THAT(json, Contains("\"family\":\"(no objects)\",\"controller\":\"rmpc\",\"runs\":1"));
  CHECK(rmpc::report::replay_commands("/s.toml", records[0]).simulate ==
        "rmpc simulate --spec /s.toml --family '(no objects)' --seed 3 --controller rmpc --csv "
        "no-objects-3-rmpc.csv");
  for (const auto& r : records) {
    const auto replay = rmpc::report::replay_commands(options.spec_file, r);
    CHECK_THAT(json, Contains(replay.simulate));
    CHECK_THAT(json, Contains(replay.report));
  }
  CHECK(rmpc::report::replay_commands(options.spec_file, records[2]).simulate ==
        "rmpc simulate --spec '/campaigns/my spec.toml' --family at-transfer --seed 3 "
        "--controller rmpc --csv at-transfer-3-rmpc.csv");
  CHECK(rmpc::report::replay_commands(options.spec_file, records[2]).report ==
        "rmpc report --spec '/campaigns/my spec.toml' --family at-transfer --seed 3 --run "
        "at-transfer-3-rmpc.csv --out at-transfer-3-rmpc.html");
  CHECK(rmpc::report::replay_commands("/a/it's.toml", records[0])
            .simulate.starts_with("rmpc simulate --spec '/a/it'\\''s.toml' "));

  const auto assets = rmpc::report::ReportAssets::load(rmpc::report::ReportAssets::default_dir());
  std::string html = rmpc::report::campaign_html_report(assets, options.title, json);
  CHECK_THAT(html, Contains("<title>campaign tiny</title>"));
  CHECK_THAT(html, Contains(assets.campaign_js.substr(0, 200)));
  CHECK_THAT(html, Contains("uPlot"));
  CHECK(html.find("WebGLRenderer") == std::string::npos);  // no three.js on this page
  // Nothing is fetched: the one address in the page is uPlot's banner comment.
  const std::string banner = "/*! https://github.com/leeoniya/uPlot";
  REQUIRE(html.find(banner) != std::string::npos);
  html.erase(html.find(banner), banner.size());
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("src=") == std::string::npos);
}

TEST_CASE("rmpc report --campaign reads the store without writing and refuses what is not one") {
  const std::filesystem::path dir = work_dir("campaign");
  const std::filesystem::path spec_file = dir / "tiny.toml", db = dir / "tiny.sqlite",
                              out = dir / "campaign.html";
  write(spec_file, kCampaignSpec);
  const auto spec = rmpc::campaign::load_campaign_spec(spec_file);
  {
    rmpc::campaign::ResultStore store(db,
                                      {spec.name, spec.text, spec.base_text,
                                       rmpc::config::arm_fingerprint(spec.base.arm), "another"},
                                      spec_file);
    for (const auto& r : campaign_records()) store.insert(r);
  }
  const std::string bytes = read(db);
  std::string err;
  REQUIRE(rmpc_cli("report --campaign " + db.string() + " --out " + out.string(), dir, err) == 0);
  CHECK_THAT(err, Contains("made by another build of rmpc"));  // its code fingerprint
  CHECK(read(db) == bytes);
  const std::string html = read(out);
  CHECK_THAT(html,
             Contains("rmpc simulate --spec " + spec_file.string() +
                      " --family crossings --seed 4 --controller ssm --csv crossings-4-ssm.csv"));
  CHECK_THAT(html, Contains("\"same_build\":false"));
  std::filesystem::remove(out);

  // A missing store is refused, and not created; so is a file that is not a store.
  CHECK(rmpc_cli("report --campaign " + (dir / "none.sqlite").string() + " --out " + out.string(),
                 dir, err) == 1);
  CHECK_THAT(err, Contains((dir / "none.sqlite").string() + ": no such file"));
  CHECK_FALSE(std::filesystem::exists(dir / "none.sqlite"));
  CHECK(rmpc_cli("report --campaign " + spec_file.string() + " --out " + out.string(), dir, err) ==
        1);
  CHECK_THAT(err, Contains(spec_file.string() + ": not the results of rmpc campaign"));
  CHECK_FALSE(std::filesystem::exists(out));
  // The base scenario is checked against the stored text (here: the spec names another file).
  std::filesystem::create_directories(dir / "scenarios");
  write(dir / "scenarios" / "short.toml", read(kScenarioFile) + "# changed\n");
  std::filesystem::create_directories(dir / "arms");
  std::filesystem::copy_file(kSource / "examples" / "arms" / "default-arm.toml",
                             dir / "arms" / "default-arm.toml");
  write(dir / "moved.toml",
        rmpc::testing::replace_line(kCampaignSpec, 2, "base = \"scenarios/short.toml\""));
  {
    const auto moved = rmpc::campaign::load_campaign_spec(dir / "moved.toml");
    rmpc::campaign::ResultStore store(dir / "moved.sqlite",
                                      {moved.name, moved.text, read(kScenarioFile),
                                       rmpc::config::arm_fingerprint(moved.base.arm), "x"},
                                      dir / "moved.toml");
  }
  CHECK(rmpc_cli("report --campaign " + (dir / "moved.sqlite").string() + " --out " + out.string(),
                 dir, err) == 1);
  CHECK_THAT(err, Contains("the base scenario " + (dir / "scenarios" / "short.toml").string() +
                           " has changed"));
  CHECK_FALSE(std::filesystem::exists(out));
  // A run report's flags do not go with --campaign; nor does writing over the store.
  CHECK(rmpc_cli("report --campaign " + db.string() + " --scenario " + kScenarioFile.string() +
                     " --out " + out.string(),
                 dir, err) == 2);
  CHECK_THAT(err, Contains("--campaign makes a campaign's report"));
  CHECK(rmpc_cli("report --campaign " + db.string() + " --out " + db.string(), dir, err) == 2);
  CHECK_THAT(err, Contains("is the results file itself"));
  CHECK(read(db) == bytes);
}
