// rmpc::campaign: the spec's located errors, the families' draws, the Clopper-Pearson bound,
// runs identical on 1 and 2 workers, a campaign killed (SIGKILL) and resumed, the store read
// back without writing, and a stored run replayed by rmpc simulate --spec with its figures.
#include <fcntl.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "file_text.h"
#include "rmpc/campaign/campaign_pool.h"
#include "rmpc/campaign/campaign_runner.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/campaign_statistics.h"
#include "rmpc/campaign/clopper_pearson.h"
#include "rmpc/campaign/result_store.h"
#include "rmpc/campaign/stored_campaign_spec.h"
#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/config/config_error.h"
#include "rmpc/control/arm_envelope.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/report/report_run.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using namespace rmpc::campaign;
using Catch::Matchers::Contains;

namespace {

const std::string kShort = RMPC_SOURCE_DIR "/examples/scenarios/short.toml";

// A tiny campaign on short.toml (one cycle): two families, `seeds` seeds, both controllers.
std::string tiny_spec(int seeds) {
  return "name = \"tiny\"\nbase = \"" + kShort +
         "\"\nfirst_seed = 3\nseeds = " + std::to_string(seeds) +
         "\ncontrollers = [\"rmpc\", \"ssm\"]\n"
         "\n[[families]]\nname = \"crossings\"\nkind = \"crossing\"\ncount = [1, 2]\n"
         "start = [0.0, 8.0]\nradius = [0.2, 0.4]\nheight = [2.0, 4.5]\nspeed = [0.3, 1.0]\n"
         "miss_distance = [2.6, 4.5]\nstation_clearance = 0.0\n"
         "\n[[families]]\nname = \"late\"\nkind = \"late\"\ncount = [1, 1]\nstart = [0.0, 8.0]\n"
         "radius = [0.3, 0.3]\nheight = [2.0, 2.5]\nspeed = [0.3, 0.6]\n"
         "miss_distance = [1.0, 3.0]\nappear_radius = [4.0, 5.0]\nsensor_delay = [0.15, 0.15]\n";
}

CampaignSpec parse(const std::string& text) {
  return parse_campaign_spec(text, "spec.toml", RMPC_SOURCE_DIR "/examples/campaigns");
}

// The ConfigError's what() for a spec text.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const rmpc::config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

fs::path temp_dir(const std::string& name) {
  return rmpc_test::scratch_dir("campaign_test", name);
}

// The records without their wall-time columns, as text.
std::vector<std::string> deterministic(const std::vector<RunRecord>& records) {
  std::vector<std::string> out;
  for (const RunRecord& r : records) {
    std::string row = r.family + "," + std::to_string(r.seed) + "," + r.controller;
    for (const RunColumn& c : run_columns()) {
      if (c.wall) continue;
      if (const auto* l = std::get_if<long RunRecord::*>(&c.field))
        row += "," + std::to_string(r.**l);
      else
        row += "," + fmt::format("{:.17g}", r.*std::get<double RunRecord::*>(c.field));
    }
    out.push_back(row);
  }
  return out;
}

CampaignIdentity identity_of(const CampaignSpec& spec) {
  return {spec.name, spec.text, spec.base_text, "arm", "code"};
}

long rows_in(const fs::path& db) {
  sqlite3* h = nullptr;
  long n = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 5000);  // the campaign may be committing a run
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT count(*) FROM runs", -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW)
      n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

// The deterministic columns of every stored run, as text, in key order.
std::vector<std::string> stored_rows(const fs::path& db) {
  std::string cols = "family, seed, controller";
  for (const RunColumn& c : run_columns())
    if (!c.wall) cols += std::string(", quote(") + c.name + ")";
  sqlite3* h = nullptr;
  std::vector<std::string> out;
  REQUIRE(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  REQUIRE(sqlite3_prepare_v2(
              h, ("SELECT " + cols + " FROM runs ORDER BY family, seed, controller").c_str(), -1,
              &s, nullptr) == SQLITE_OK);
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string row;
    for (int i = 0; i < sqlite3_column_count(s); ++i)
      row += std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, i))) + ",";
    out.push_back(row);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

// A program (argv[0] its path) with its output to a log; the child's pid.
pid_t start(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

std::vector<std::string> campaign_command(const fs::path& spec, const fs::path& db, int workers) {
  return {RMPC_BINARY, "campaign",  "--spec",    spec.string(),
          "--out",     db.string(), "--workers", std::to_string(workers)};
}

// rmpc campaign --spec spec --out db --workers 1, its output to a log; the child's pid.
pid_t start_campaign(const fs::path& spec, const fs::path& db, const fs::path& log) {
  return start(campaign_command(spec, db, 1), log);
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

struct Exit {
  int code = -1;
  std::string err;
};

// `rmpc args`, its stdout dropped and its stderr kept, within a time limit.
Exit rmpc_cli(const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "stderr.txt";
  const int status = std::system(
      ("timeout 120 " RMPC_BINARY " " + args + " >/dev/null 2>" + log.string()).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, rmpc_test::file_text(log)};
}

void sql(const fs::path& db, const std::string& statement) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  CHECK(sqlite3_exec(h, statement.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(h);
}

// The names in dir, to tell that nothing was added.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A copy of short.toml and its arm under dir (scenarios/, arms/), for changing them.
fs::path copy_short_scenario(const fs::path& dir) {
  fs::create_directories(dir / "scenarios");
  fs::create_directories(dir / "arms");
  fs::copy_file(kShort, dir / "scenarios" / "short.toml");
  fs::copy_file(RMPC_SOURCE_DIR "/examples/arms/default-arm.toml",
                dir / "arms" / "default-arm.toml");
  return dir / "scenarios" / "short.toml";
}

}  // namespace

TEST_CASE("a bad campaign spec is a located error") {
  const std::string good = tiny_spec(2);
  REQUIRE_NOTHROW(parse(good));
  // An unknown key in a family, at its line.
  CHECK_THAT(error_of(replaced(good, "station_clearance = 0.0", "station_clerance = 0.0")),
             Contains("spec.toml:16: families[0].station_clerance: unknown key"));
  // An empty range, and a range of no numbers.
  CHECK_THAT(error_of(replaced(good, "speed = [0.3, 1.0]", "speed = [1.0, 0.3]")),
             Contains("spec.toml:14: families[0].speed: min 1 is above max 0.3: the range is "
                      "empty"));
  CHECK_THAT(error_of(replaced(good, "speed = [0.3, 1.0]", "speed = []")),
             Contains("spec.toml:14: families[0].speed: expected an array of 2 numbers"));
  // Zero seeds.
  CHECK_THAT(error_of(replaced(good, "seeds = 2", "seeds = 0")),
             Contains("spec.toml:4: seeds: 0 is outside the allowed range [1, 100000]"));
  // And the rest, each at its key.
  CHECK_THAT(error_of(replaced(good, "kind = \"crossing\"", "kind = \"walk\"")),
             Contains("spec.toml:9: families[0].kind: unknown kind 'walk'"));
  CHECK_THAT(error_of(replaced(good, "[\"rmpc\", \"ssm\"]", "[\"rmpc\", \"mpc\"]")),
             Contains("spec.toml:5: controllers[1]: expected \"rmpc\", \"ssm\", \"rmpc+monitor\""));
  CHECK_THAT(error_of(replaced(good, "count = [1, 2]", "count = [1, 2.5]")),
             Contains("spec.toml:10: families[0].count: 2.5 is not a whole number"));
  CHECK_THAT(error_of(replaced(good, "speed = [0.3, 1.0]", "speed = [0.3, 1e9]")),
             Contains("families[0].speed[1]: max = 1000000000 is outside the plausible range"));
  CHECK_THAT(error_of(replaced(good, "miss_distance = [2.6, 4.5]", "miss_distance = [2.6, 9]")),
             Contains("families[0].miss_distance: max 9 is not below the base scenario's "
                      "detection radius 8"));
  CHECK_THAT(error_of(replaced(good, "appear_radius = [4.0, 5.0]", "appear_radius = [2.0, 5.0]")),
             Contains("families[1].miss_distance: max 3 is not below appear_radius's min 2"));
  CHECK_THAT(error_of(replaced(good, "name = \"late\"", "name = \"crossings\"")),
             Contains("families[1].name: a family named 'crossings' is already defined"));
  CHECK_THAT(error_of(replaced(good, "name = \"late\"", "name = \"late one\"")),
             Contains("families[1].name: 'late one' may hold only letters"));
  CHECK_THAT(error_of(replaced(good, "base = \"" + kShort, "base = \"" + kShort + ".missing")),
             Contains("spec.toml:2: base: scenario file"));
  CHECK_THAT(error_of(replaced(good, "first_seed = 3", "first_seed = 9223372036854775807")),
             Contains("spec.toml:3: first_seed: 9223372036854775807 leaves no room for 2 seeds"));
  CHECK_THAT(error_of(replaced(good, "first_seed = 3\n", "first_seed = 3\ncolour = 1\n")),
             Contains("spec.toml:4: colour: unknown key"));
  CHECK_THAT(error_of(replaced(good, "station_clearance = 0.0", "station_clearance = 50.0")),
             Contains("spec.toml:7: families[0]: no path in the miss_distance range keeps 50 m"));
}

namespace {

// tiny_spec with a faults table on its last family ("late", one object per run).
constexpr const char* kFamilyFaults =
    "\n[families.faults]\nerror_factor = 2.0\nspeed_factor = 4.0\n"
    "\n[families.faults.dropout]\nrate = 0.0\nsamples = 5\nobject = 0\ntimes = [3.0]\n";

}  // namespace

TEST_CASE("a family's faults table: the scenario's keys, applied to each of its runs") {
  const std::string text = tiny_spec(2) + kFamilyFaults;
  const CampaignSpec spec = parse(text);
  REQUIRE(spec.families.size() == 2);
  CHECK_FALSE(spec.families[0].faults);
  REQUIRE(spec.families[1].faults);
  CHECK(spec.families[1].faults->any);
  CHECK(spec.families[1].faults->speed_factor == 4.0);
  CHECK(spec.families[1].faults->dropout.times == std::vector<double>{3.0});
  // On top of the family's objects; the other family keeps the base's (none).
  const rmpc::sim::Scenario faulty = run_scenario(spec, spec.families[1], 3);
  CHECK(faulty.faults.any);
  CHECK(faulty.faults.error_factor == 2.0);
  CHECK(faulty.objects.size() == 1);
  CHECK_FALSE(run_scenario(spec, spec.families[0], 3).faults.any);
  // Each run: the truth 4 times as fast as drawn, flagged beyond the speed the base assumes
  // (short.toml: 1 m/s); the dropout injected.
  const CampaignRunner runner(spec);
  const RunRecord r = runner.run(spec.families[1], 3, "ssm");
  CHECK(r.fastest == Approx(4.0 * faulty.objects[0].v.norm()));
  CHECK(r.beyond_assumed_speed == 1);
  CHECK(r.faults_injected >= 1);
  CHECK(runner.run(spec.families[0], 3, "ssm").faults_injected == 0);
  // Stored with the results: a store made with another faults table is refused.
  const fs::path dir = temp_dir("family-faults");
  { ResultStore store(dir / "r.sqlite", identity_of(spec), "spec.toml"); }
  const CampaignSpec other = parse(replaced(text, "error_factor = 2.0", "error_factor = 3.0"));
  CHECK_THROWS_WITH(ResultStore(dir / "r.sqlite", identity_of(other), "spec.toml"),
                    Contains("another campaign spec") && Contains("refusing to resume"));
  fs::remove_all(dir);
}

TEST_CASE("examples/campaigns/faults.toml: one family per fault, each injecting it") {
  const CampaignSpec spec =
      load_campaign_spec(fs::path(RMPC_SOURCE_DIR) / "examples" / "campaigns" / "faults.toml");
  CHECK(spec.seeds == 50);
  REQUIRE(spec.families.size() == 15);
  CHECK(spec.base.guard);
  CHECK_FALSE(spec.base.faults.any);
  CHECK(spec.families[0].name == "none");
  CHECK_FALSE(spec.families[0].faults);
  const CampaignRunner runner(spec);
  for (std::size_t i = 1; i < spec.families.size(); ++i) {
    const Family& f = spec.families[i];
    INFO(f.name);
    REQUIRE(f.faults);
    const bool solver = f.faults->solver.fail_every > 0 || f.faults->solver.slow_every > 0;
    const bool plant = f.faults->plant.actuator != rmpc::model::ActuatorModel::kZeroOrderHold;
    // One run each (the solver's faults are the RMPC's): the fault is seen in its record.
    const RunRecord r = runner.run(f, 1, solver ? "rmpc" : "ssm");
    if (solver)
      CHECK(r.fallbacks_injected > 0);
    else if (f.faults->speed_factor > 1.0)
      CHECK(r.beyond_assumed_speed == 1);
    else if (plant)
      CHECK(r.done == 1);
    else if (f.faults->error_factor == 1.0 && f.faults->position_noise == 0.0)
      CHECK(r.faults_injected > 0);
    CHECK(r.collisions == 0);
  }
}

TEST_CASE("a '+monitor' controller: the spec's safety monitor on the same runs") {
  const std::string kMonitor =
      "\n[monitor]\nobject_speed = 1.6\nlag = 0.0\nmargin = 0.1\nposition_tolerance = 0.1\n";
  // [monitor] is a top-level table: it goes before the first [[families]].
  const auto with_monitor = [&](const std::string& controllers, const std::string& table) {
    std::string text = replaced(tiny_spec(2), "controllers = [\"rmpc\", \"ssm\"]\n",
                                "controllers = " + controllers + "\n" + table);
    return text;
  };
  const CampaignSpec spec = parse(with_monitor("[\"ssm\", \"ssm+monitor\"]", kMonitor));
  REQUIRE(spec.monitor);
  CHECK(spec.controllers == std::vector<std::string>{"ssm", "ssm+monitor"});
  CHECK(base_controller("ssm+monitor") == "ssm");
  CHECK(base_controller("rmpc") == "rmpc");
  CHECK_FALSE(run_scenario(spec, spec.families[0], 3, "ssm").monitor);
  const rmpc::sim::Scenario watched = run_scenario(spec, spec.families[0], 3, "ssm+monitor");
  REQUIRE(watched.monitor);
  CHECK(watched.monitor->object_speed == 1.6);
  // The run is keyed by the campaign's name for it, and is the baseline's run with the monitor.
  const CampaignRunner runner(spec);
  const RunRecord plain = runner.run(spec.families[0], 3, "ssm");
  const RunRecord monitored = runner.run(spec.families[0], 3, "ssm+monitor");
  CHECK(plain.controller == "ssm");
  CHECK(monitored.controller == "ssm+monitor");
  CHECK(plain.monitor_interventions == 0);
  CHECK(monitored.objects == plain.objects);

  // A family's own monitor table replaces the spec's in its "+monitor" runs.
  const CampaignSpec lagged =
      parse(with_monitor("[\"ssm+monitor\"]", kMonitor) +
            "\n[families.monitor]\nobject_speed = 1.0\nlag = 0.1\nmargin = 0.2\n"
            "position_tolerance = 0.1\n");
  REQUIRE(lagged.families[1].monitor);
  CHECK(run_scenario(lagged, lagged.families[1], 3, "ssm+monitor").monitor->lag == 0.1);
  CHECK(run_scenario(lagged, lagged.families[0], 3, "ssm+monitor").monitor->lag == 0.0);

  // Refused, at the key: a "+monitor" controller without [monitor], a bad monitor key, a base
  // scenario with its own [monitor].
  CHECK_THAT(error_of(with_monitor("[\"rmpc+monitor\"]", "")),
             Contains("spec.toml:5: controllers[0]: 'rmpc+monitor' needs the spec's [monitor]"));
  CHECK_THAT(error_of(with_monitor("[\"rmpc+watch\"]", kMonitor)),
             Contains("controllers[0]: expected \"rmpc\", \"ssm\", \"rmpc+monitor\""));
  CHECK_THAT(error_of(with_monitor("[\"ssm\"]", replaced(kMonitor, "lag = 0.0", "lag = -1"))),
             Contains("monitor.lag") && Contains("outside the plausible range [0, 10] s"));
  const fs::path dir = temp_dir("monitored-base");
  {
    const std::string arm = "\"" RMPC_SOURCE_DIR "/examples/arms/default-arm.toml\"";
    std::ofstream(dir / "base.toml")
        << replaced(rmpc_test::file_text(kShort), "\"../arms/default-arm.toml\"", arm) << kMonitor;
  }
  const std::string own = replaced(tiny_spec(1), kShort, (dir / "base.toml").string());
  CHECK_THAT(error_of(own),
             Contains("base: ") && Contains("has a [monitor] table: move it into the spec"));
  fs::remove_all(dir);
}

TEST_CASE("a bad family faults table is an error at its spec line and key") {
  const std::string text = tiny_spec(2) + kFamilyFaults;
  const auto line_of = [&](const std::string& t, const std::string& key) {
    return std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.find(key)), '\n') + 1;
  };
  const auto check = [&](const std::string& from, const std::string& to, const std::string& key,
                         const std::string& message) {
    const std::string bad = replaced(text, from, to);
    CHECK_THAT(error_of(bad),
               Contains(fmt::format("spec.toml:{}: {}: {}", line_of(bad, to), key, message)));
  };
  check("speed_factor = 4.0", "speed_factor = 0.5", "families[1].faults.speed_factor",
        "0.5 is outside the plausible range [1, 10]");
  check("error_factor = 2.0", "error_factor = -1", "families[1].faults.error_factor",
        "-1 is outside the plausible range [0, 100]");
  check("samples = 5", "samples = 0", "families[1].faults.dropout.samples",
        "0 is outside the allowed range [1, 1000000]");
  check("object = 0", "object = 1", "families[1].faults.dropout.object",
        "object 1 is not one of the family's 1 objects (ids 0 to 0; -1: all)");
  check("[families.faults.dropout]", "[families.faults.dropot]", "families[1].faults.dropot",
        "unknown key");
  check("[families.faults]", "[families.fault]", "families[1].fault", "unknown key");
  // Its objects beyond any plausible speed at speed_factor.
  const std::string fast = replaced(replaced(text, "speed = [0.3, 0.6]", "speed = [0.3, 3.0]"),
                                    "speed_factor = 4.0", "speed_factor = 8.0");
  CHECK_THAT(error_of(fast), Contains(fmt::format("spec.toml:{}: families[1].faults.speed_factor: "
                                                  "8 makes the family's fastest object (3 m/s) "
                                                  "move at 24 m/s, above the limit of 20 m/s",
                                                  line_of(fast, "speed_factor = 8.0"))));
}

TEST_CASE("the statistics count contacts, stops and fallbacks by cause, and interventions") {
  const CampaignSpec spec = parse(tiny_spec(2));
  RunRecord a;
  a.family = "crossings", a.seed = 3, a.controller = "rmpc";
  a.done = 1, a.completion_time = 30.0, a.min_clearance = 0.2;
  a.collisions = 2, a.unavoidable_contacts = 1, a.struck_while_stopped = 1;
  a.stops_at_base = 1, a.stops_critical = 2, a.stops_object_lost = 3, a.stops_never_valid = 4;
  a.fallbacks_failed = 1, a.fallbacks_over_time = 2, a.fallbacks_over_iterations = 3;
  a.fallbacks_injected = 4, a.monitor_interventions = 5;
  a.faults_injected = 6, a.measurements_rejected = 7;
  RunRecord b = a;
  b.seed = 4, b.collisions = 0, b.unavoidable_contacts = 2, b.struck_while_stopped = 0;
  b.monitor_interventions = 1, b.done = 0;
  const auto stats = campaign_statistics(spec, {a, b});
  const auto row = std::find_if(stats.begin(), stats.end(), [](const FamilyStatistics& s) {
    return s.family == "crossings" && s.controller == "rmpc";
  });
  REQUIRE(row != stats.end());
  CHECK(row->runs == 2);
  CHECK(row->collided == 1);
  CHECK(row->collisions == 2);
  CHECK(row->unavoidable == 3);
  CHECK(row->struck == 1);
  CHECK(row->stops_by.at_base == 2);
  CHECK(row->stops_by.critical == 4);
  CHECK(row->stops_by.object_lost == 6);
  CHECK(row->stops_by.never_valid == 8);
  CHECK(row->fallbacks_by.failed == 2);
  CHECK(row->fallbacks_by.over_time == 4);
  CHECK(row->fallbacks_by.over_iterations == 6);
  CHECK(row->fallbacks_by.injected == 8);
  CHECK(row->monitor_interventions == 6);
  CHECK(row->faults_injected == 12);
  CHECK(row->measurements_rejected == 14);
  CHECK(row->unfinished == 1);
  // Printed in a table of their own, per family and controller.
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  print_causes_table(f, stats);
  std::rewind(f);
  std::string printed;
  for (int c; (c = std::fgetc(f)) != EOF;) printed += static_cast<char>(c);
  std::fclose(f);
  CHECK_THAT(printed, Contains("unavoid") && Contains("monitor") && Contains("object lost"));
  CHECK_THAT(printed, Contains("crossings"));
  // Stored per run: the record's bytes, the store's column, and the run's summary.
  CHECK(decode_record(encode_record(a)).monitor_interventions == 5);
  const fs::path dir = temp_dir("causes");
  {
    ResultStore store(dir / "r.sqlite", identity_of(spec), "spec.toml");
    store.insert(a);
    REQUIRE(store.records().size() == 1);
    CHECK(store.records()[0].monitor_interventions == 5);
    CHECK(store.records()[0].unavoidable_contacts == 1);
  }
  sql(dir / "r.sqlite", "ALTER TABLE runs DROP COLUMN monitor_interventions");
  CHECK_THROWS_WITH(ResultStore::read_only(dir / "r.sqlite"),
                    Contains("not the results of rmpc campaign (no such column: "
                             "monitor_interventions)"));
  rmpc::sim::RunResult run;
  run.controller = "rmpc";
  run.summary.monitor_interventions = 3;
  CHECK(make_record("crossings", 3, run, spec.base, spec.assumed_max_speed).monitor_interventions ==
        3);
  fs::remove_all(dir);
}

TEST_CASE("the statistics: time lost over the baseline's where it lost 5 s, prediction misses") {
  const CampaignSpec spec = parse(tiny_spec(3));
  const auto record = [](const std::string& family, std::int64_t seed, const char* controller,
                         double completion) {
    RunRecord r;
    r.family = family, r.seed = seed, r.controller = controller;
    r.done = 1, r.completion_time = completion;
    return r;
  };
  std::vector<RunRecord> records = {
      record(kReferenceFamily, 3, "rmpc", 20.0), record(kReferenceFamily, 3, "ssm", 21.0),
      // Lost 2 s against the baseline's 10 s: 0.2.
      record("crossings", 3, "rmpc", 22.0), record("crossings", 3, "ssm", 31.0),
      // The baseline lost 4 s, under 5: no ratio.
      record("crossings", 4, "rmpc", 20.5), record("crossings", 4, "ssm", 25.0),
      // Lost 6 s against 12 s: 0.5.
      record("crossings", 5, "rmpc", 26.0), record("crossings", 5, "ssm", 33.0)};
  records[2].prediction_misses = 3;
  records[6].prediction_misses = 1;
  const auto stats = campaign_statistics(spec, records);
  const auto row = [&](const char* controller) {
    const auto it = std::find_if(stats.begin(), stats.end(), [&](const FamilyStatistics& s) {
      return s.family == "crossings" && s.controller == controller;
    });
    REQUIRE(it != stats.end());
    return *it;
  };
  const FamilyStatistics rmpc = row("rmpc"), ssm = row("ssm");
  CHECK(rmpc.lost.n == 3);
  CHECK(rmpc.lost.worst == Approx(6.0));
  REQUIRE(rmpc.lost_ratio.n == 2);
  CHECK(rmpc.lost_ratio.worst == Approx(0.5));
  CHECK(rmpc.lost_ratio.median >= 0.2);
  CHECK(rmpc.lost_ratio.median <= 0.5);
  CHECK(ssm.lost_ratio.n == 0);  // the baseline against itself: none
  CHECK(rmpc.prediction_misses == 4);
  CHECK(rmpc.with_miss == 2);
  CHECK(ssm.prediction_misses == 0);
  const auto printed = [&](void (*print)(std::FILE*, const std::vector<FamilyStatistics>&)) {
    std::FILE* f = std::tmpfile();
    REQUIRE(f != nullptr);
    print(f, stats);
    std::rewind(f);
    std::string text;
    for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
    std::fclose(f);
    return text;
  };
  CHECK_THAT(printed(print_campaign_table), Contains("lost / ssm's") && Contains("0.500"));
  CHECK_THAT(printed(print_causes_table), Contains("pred misses") && Contains(" 2/4 "));
  // Stored per run, and taken from the run's summary.
  CHECK(decode_record(encode_record(records[2])).prediction_misses == 3);
  rmpc::sim::RunResult run;
  run.controller = "rmpc";
  run.summary.prediction_misses = 7;
  CHECK(make_record("crossings", 3, run, spec.base, spec.assumed_max_speed).prediction_misses == 7);
}

TEST_CASE("a crossing family's motion table moves its objects as [random.motion] does") {
  const CampaignSpec spec = load_campaign_spec(RMPC_SOURCE_DIR "/examples/campaigns/motion.toml");
  REQUIRE(spec.families.size() == 6);
  using rmpc::sim::DrawnMotionKind;
  const std::pair<const char*, std::optional<DrawnMotionKind>> expected[] = {
      {"straight", std::nullopt},
      {"walker", DrawnMotionKind::kWalker},
      {"stop-and-go", DrawnMotionKind::kStopAndGo},
      {"cart", DrawnMotionKind::kCart},
      {"approach", DrawnMotionKind::kApproach},
      {"keep-away", DrawnMotionKind::kKeepAway}};
  for (std::size_t i = 0; i < spec.families.size(); ++i) {
    const Family& f = spec.families[i];
    INFO(f.name);
    CHECK(f.name == expected[i].first);
    REQUIRE(f.objects.motion.has_value() == expected[i].second.has_value());
    if (f.objects.motion) CHECK(f.objects.motion->kind == *expected[i].second);
    const auto sc = run_scenario(spec, f, 1);
    REQUIRE(!sc.objects.empty());
    for (const auto& c : sc.objects) {
      CHECK(c.acceleration_bound() ==
            (f.objects.motion ? f.objects.motion->top_acceleration : 0.0));
      CHECK(c.t_end > c.t_start);
    }
    if (f.objects.motion && f.objects.motion->kind == DrawnMotionKind::kCart) {
      // From rest, and from rest again after stopping at each of its legs' ends.
      const auto& c = sc.objects[0];
      const auto at_rest =
          std::count_if(c.path.begin(), c.path.end(), [](const auto& g) { return g.v.isZero(); });
      CHECK(at_rest >= 4);
      CHECK(c.path.front().v.isZero());
      // Standing at the end of its line, on the detection circle, when it leaves.
      CHECK(c.path.back().position(c.path.back().t0).norm() ==
            Approx(spec.base.detection_radius).epsilon(1e-9));
    }
  }
  // A bad motion table, at its key; none for a kind that does not walk a line.
  const std::string good = tiny_spec(2);
  const std::string cart =
      "station_clearance = 0.0\nmotion = { model = \"cart\", "
      "top_acceleration = 0.4, legs = 3 }";
  REQUIRE_NOTHROW(parse(replaced(good, "station_clearance = 0.0", cart)));
  CHECK_THAT(
      error_of(replaced(good, "station_clearance = 0.0", replaced(cart, "cart", "teleport"))),
      Contains("families[0].motion.model: 'teleport' is not a motion model for drawn "
               "objects (expected one of: walker, stop_and_go, cart, approach, keep_away)"));
  CHECK_THAT(
      error_of(replaced(good, "station_clearance = 0.0", replaced(cart, "legs = 3", "legs = 0"))),
      Contains("families[0].motion.legs: 0 is outside the allowed range [1, 20]"));
  CHECK_THAT(error_of(replaced(good, "sensor_delay = [0.15, 0.15]",
                               "motion = { model = \"cart\", top_acceleration = 0.4, legs = 3 }")),
             Contains("families[1].motion: unknown key"));
}

TEST_CASE("each family kind draws by its rule, the same for the same seed") {
  const CampaignSpec spec = load_campaign_spec(RMPC_SOURCE_DIR "/examples/campaigns/default.toml");
  REQUIRE(spec.families.size() == 9);
  const double r_detect = spec.base.detection_radius;
  for (const Family& f : spec.families)
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto sc = run_scenario(spec, f, seed);
      const auto again = run_scenario(spec, f, seed);
      REQUIRE(sc.objects.size() == again.objects.size());
      CHECK(static_cast<int>(sc.objects.size()) >= f.objects.count_min);
      CHECK(static_cast<int>(sc.objects.size()) <= f.objects.count_max);
      for (std::size_t i = 0; i < sc.objects.size(); ++i) {
        const auto& c = sc.objects[i];
        CHECK(c.p0 == again.objects[i].p0);
        CHECK(c.v == again.objects[i].v);
        CHECK(c.t_end > c.t_start);
        using rmpc::sim::FamilyKind;
        switch (f.objects.kind) {
          case FamilyKind::kTall:
            CHECK(c.height > rmpc::sim::tall_threshold(spec.base.arm));
            break;
          case FamilyKind::kLate:
            CHECK(c.p0.norm() <= f.objects.appear_radius.upper + 1e-9);
            CHECK(c.p0.norm() < r_detect);
            break;
          case FamilyKind::kStanding:
            CHECK(c.v.isZero());
            break;
          case FamilyKind::kCrowd:
            CHECK(c.v == sc.objects[0].v);  // walking together
            break;
          default:
            break;
        }
      }
    }
  // Another seed, other objects; the sensor seeded from it too.
  const auto a = run_scenario(spec, spec.families[0], 1),
             b = run_scenario(spec, spec.families[0], 2);
  CHECK(a.sensor.seed != b.sensor.seed);
  CHECK(a.objects[0].p0 != b.objects[0].p0);
  // The sensor at its bounds.
  CHECK(run_scenario(spec, spec.families[7], 1).sensor.delay_min == 0.15);
}

TEST_CASE("a phased object passes closest to the base at its phase's time") {
  const CampaignSpec spec =
      parse(replaced(replaced(replaced(tiny_spec(1), "kind = \"crossing\"", "kind = \"phased\""),
                              "start = [0.0, 8.0]\nradius = [0.2, 0.4]",
                              "phase = \"transfer\"\noffset = [0.0, 0.0]\nradius = [0.2, 0.4]"),
                     "station_clearance = 0.0\n", ""));
  const rmpc::control::NominalTrajectory nominal(spec.base.arm, spec.base.task);
  std::vector<double> starts;  // of the transfers
  for (double t = 0.0, before = -1.0; t <= nominal.duration(); t += spec.base.arm.dt) {
    if (nominal.phase(t) == rmpc::control::Phase::kTransfer && before < 0.0) starts.push_back(t);
    before = nominal.phase(t) == rmpc::control::Phase::kTransfer ? t : -1.0;
  }
  REQUIRE_FALSE(starts.empty());
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    for (const auto& c : run_scenario(spec, spec.families[0], seed).objects) {
      const double closest = c.t_start - c.p0.dot(c.v) / c.v.squaredNorm();
      const double miss = (c.p0 + c.v * (closest - c.t_start)).norm();
      CHECK(std::abs(closest - starts[0]) < 1e-9);  // one cycle: one transfer
      CHECK(miss >= 2.6 - 1e-9);
      CHECK(miss <= 4.5 + 1e-9);
    }
}

TEST_CASE("after a protective stop straight from the nominal mode the arm resumes, not repeats") {
  // base-walkers seed 3 of the default campaign: a walker stops the arm at the base in its last
  // cycle before the RMPC has taken over; the plan passes the stopped pose a cycle earlier too,
  // and the rejoin must not go back there and redo the cycle.
  const CampaignSpec spec = load_campaign_spec(RMPC_SOURCE_DIR "/examples/campaigns/default.toml");
  const auto family = std::find_if(spec.families.begin(), spec.families.end(),
                                   [](const Family& f) { return f.name == "base-walkers"; });
  REQUIRE(family != spec.families.end());
  const CampaignRunner runner(spec);
  const RunRecord r = runner.run(*family, 3, "rmpc");
  REQUIRE(r.done == 1);
  REQUIRE(r.stops_at_base >= 1);
  CHECK(r.collisions == 0);
  const rmpc::control::NominalTrajectory nominal(spec.base.arm, spec.base.task);
  // Lost: the stop, and a few seconds of the RMPC's way around the walkers; a cycle is 12.5 s.
  CHECK(r.completion_time - nominal.duration() < r.time_stopped + 0.5 * nominal.cycle_duration());
}

TEST_CASE("Clopper-Pearson upper bounds match the exact binomial values") {
  CHECK(regularized_beta(0.5, 2.0, 3.0) == Approx(11.0 / 16.0).margin(1e-12));
  CHECK(regularized_beta(0.3, 1.0, 1.0) == Approx(0.3).margin(1e-12));
  CHECK(beta_quantile(0.6875, 2.0, 3.0) == Approx(0.5).margin(1e-9));
  // 0 in n: 1 - 0.05^(1/n), about 3/n.
  CHECK(clopper_pearson_upper(0, 10) == Approx(0.25887).margin(1e-5));
  CHECK(clopper_pearson_upper(0, 100) == Approx(0.029513).margin(1e-6));
  CHECK(clopper_pearson_upper(0, 1000) * 1000 == Approx(2.9911).margin(1e-3));
  // Tabulated exact one-sided 95% bounds.
  CHECK(clopper_pearson_upper(1, 10) == Approx(0.39416).margin(1e-5));
  CHECK(clopper_pearson_upper(5, 10) == Approx(0.77756).margin(1e-5));
  CHECK(clopper_pearson_upper(10, 10) == 1.0);
  // The defining property: P(X <= k | n, p_upper) = 0.05.
  for (const auto& [k, n] : {std::pair{2, 50}, std::pair{7, 400}, std::pair{1, 3}}) {
    const double p = clopper_pearson_upper(k, n);
    double cdf = 0.0;
    for (int i = 0; i <= k; ++i)
      cdf += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                      i * std::log(p) + (n - i) * std::log1p(-p));
    CHECK(cdf == Approx(0.05).margin(1e-9));
  }
  CHECK_THROWS(clopper_pearson_upper(3, 2));
  CHECK_THROWS(clopper_pearson_upper(0, 0));
}

TEST_CASE("a campaign's rows are the same on 1 and 2 workers, wall times aside") {
  const CampaignSpec spec = parse(tiny_spec(2));
  const CampaignRunner runner(spec);
  const fs::path dir = temp_dir("workers");
  std::vector<std::vector<std::string>> rows;
  for (const int workers : {1, 2}) {
    ResultStore store(dir / fmt::format("w{}.sqlite", workers), identity_of(spec), "spec.toml");
    CHECK(run_campaign(spec, runner, store, workers) == campaign_keys(spec).size());
    CHECK(run_campaign(spec, runner, store, workers) == 0);  // nothing missing
    rows.push_back(deterministic(store.records()));
  }
  CHECK(rows[0].size() == 10);  // 2 families x 2 seeds x 2 controllers, 2 reference runs
  CHECK(rows[0] == rows[1]);
  // The statistics of the table: per family and controller, the ratio paired with ssm.
  ResultStore store(dir / "w1.sqlite", identity_of(spec), "spec.toml");
  const std::vector<RunRecord> records = store.records();
  const auto stats = campaign_statistics(spec, records);
  REQUIRE(stats.size() == 6);
  CHECK(stats[0].family == kReferenceFamily);
  CHECK(stats[0].runs == 1);
  CHECK(stats[0].lost.worst == 0.0);
  CHECK(stats[2].family == "crossings");
  CHECK(stats[2].controller == "rmpc");
  CHECK(stats[2].runs == 2);
  CHECK(stats[2].collision_upper == Approx(clopper_pearson_upper(stats[2].collided, 2)));
  CHECK(stats[3].ratio.n == 0);  // the baseline has no ratio to itself
  // The time lost: against the same controller's run with no objects.
  for (const RunRecord& r : records)
    if (r.family == kReferenceFamily) {
      CHECK(r.objects == 0);
      REQUIRE(r.done);
    }
  const auto reference = [&](const std::string& controller) {
    for (const RunRecord& r : records)
      if (r.family == kReferenceFamily && r.controller == controller) return r.completion_time;
    return std::nan("");
  };
  for (const FamilyStatistics& s : stats) {
    if (s.completion.n == 0) continue;
    CHECK(s.lost.n == s.completion.n);
    CHECK(s.lost.worst == Approx(s.completion.worst - reference(s.controller)).margin(1e-12));
  }
  fs::remove_all(dir);
}

TEST_CASE("a results file of another campaign is refused") {
  const CampaignSpec spec = parse(tiny_spec(2));
  const fs::path dir = temp_dir("refuse");
  { ResultStore store(dir / "r.sqlite", identity_of(spec), "spec.toml"); }
  CampaignIdentity other = identity_of(spec);
  other.spec_text += "# changed\n";
  CHECK_THROWS_WITH(ResultStore(dir / "r.sqlite", other, "spec.toml"),
                    Contains("another campaign spec") && Contains("refusing to resume"));
  other = identity_of(spec);
  other.arm_fingerprint = "x";
  CHECK_THROWS_WITH(ResultStore(dir / "r.sqlite", other, "spec.toml"), Contains("another arm"));
  std::ofstream(dir / "not.sqlite") << "not a database, but long enough to be read as one....";
  CHECK_THROWS_WITH(ResultStore(dir / "not.sqlite", identity_of(spec), "spec.toml"),
                    Contains("not.sqlite"));
  CHECK_THROWS_WITH(ResultStore(dir, identity_of(spec), "spec.toml"),
                    Contains("not a regular file"));
  fs::remove_all(dir);
}

TEST_CASE("a campaign killed mid-run and started again runs only what is missing") {
  const fs::path dir = temp_dir("resume");
  const fs::path spec = dir / "spec.toml";
  std::ofstream(spec) << tiny_spec(5);  // 20 runs and 2 reference runs
  // Uninterrupted.
  REQUIRE(wait_for(start_campaign(spec, dir / "whole.sqlite", dir / "whole.log")) == 0);
  REQUIRE(rows_in(dir / "whole.sqlite") == 22);
  // Killed once some runs are stored, before the last.
  const pid_t pid = start_campaign(spec, dir / "cut.sqlite", dir / "cut.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (rows_in(dir / "cut.sqlite") < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  const int status = wait_for(pid);
  INFO("runs stored when killed: " << rows_in(dir / "cut.sqlite"));
  REQUIRE(WIFSIGNALED(status));
  const long kept = rows_in(dir / "cut.sqlite");
  CHECK(kept >= 4);
  CHECK(kept < 22);
  // Started again: the rest, and the same rows as the uninterrupted run.
  REQUIRE(wait_for(start_campaign(spec, dir / "cut.sqlite", dir / "again.log")) == 0);
  std::ifstream log(dir / "again.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Contains(fmt::format("{} already in", kept)));
  CHECK_THAT(text, Contains(fmt::format("ran {} runs", 22 - kept)));
  const std::vector<std::string> whole = stored_rows(dir / "whole.sqlite");
  CHECK(whole.size() == 22);
  CHECK(stored_rows(dir / "cut.sqlite") == whole);  // none lost, none twice, the same figures
  fs::remove_all(dir);
}

TEST_CASE("a store records the spec file's latest place, outside the identity") {
  const CampaignSpec spec = parse(tiny_spec(1));
  const fs::path dir = temp_dir("spec_file");
  const fs::path db = dir / "r.sqlite";
  { ResultStore store(db, identity_of(spec), dir / "a" / ".." / "spec.toml"); }
  CHECK(ResultStore::read_only(db).spec_file() == dir / "spec.toml");  // absolute, normal
  // Moved elsewhere with the same text: resumed, and the new place kept.
  { ResultStore store(db, identity_of(spec), dir / "moved" / "spec.toml"); }
  CHECK(ResultStore::read_only(db).spec_file() == dir / "moved" / "spec.toml");
  CHECK(ResultStore::read_only(db).identity().spec_text == spec.text);
  // A store from before the column was kept: read, it has none; resumed, it gains it.
  sql(db, "ALTER TABLE campaign DROP COLUMN spec_file");
  CHECK(ResultStore::read_only(db).spec_file().empty());
  CHECK_THROWS_WITH(stored_campaign_spec(ResultStore::read_only(db)),
                    Contains("r.sqlite: the campaign's spec file is not recorded"));
  { ResultStore store(db, identity_of(spec), dir / "spec.toml"); }
  CHECK(ResultStore::read_only(db).spec_file() == dir / "spec.toml");
  fs::remove_all(dir);
}

TEST_CASE("a store is read without writing to it, and only if it is a campaign's") {
  const CampaignSpec spec = parse(tiny_spec(1));
  const fs::path dir = temp_dir("read_only");
  { ResultStore store(dir / "r.sqlite", identity_of(spec), "spec.toml"); }
  const std::string bytes = rmpc_test::file_text(dir / "r.sqlite");
  const auto before = names_in(dir);
  {
    ResultStore store = ResultStore::read_only(dir / "r.sqlite");
    CHECK(store.records().empty());
    CHECK(store.identity().spec_name == "tiny");
    CHECK_THROWS_WITH(store.insert(RunRecord{}), Contains("readonly"));
  }
  CHECK(rmpc_test::file_text(dir / "r.sqlite") == bytes);
  CHECK(names_in(dir) == before);
  // A write left unfinished by a killed process (a hot journal): read only, it cannot be rolled
  // back, so it is refused with what to do; a writer (rmpc campaign) rolls it back.
  fs::copy_file(dir / "r.sqlite", dir / "hot.sqlite");
  const pid_t writer = fork();
  if (writer == 0) {
    sqlite3* h = nullptr;
    sqlite3_open((dir / "hot.sqlite").c_str(), &h);
    // A small cache, so that the changed pages reach the file before the commit.
    sqlite3_exec(h, "PRAGMA cache_size = 10; BEGIN; CREATE TABLE junk (x BLOB)", nullptr, nullptr,
                 nullptr);
    for (int i = 0; i < 500; ++i)
      sqlite3_exec(h, "INSERT INTO junk VALUES (zeroblob(4000))", nullptr, nullptr, nullptr);
    kill(getpid(), SIGKILL);
  }
  REQUIRE(WIFSIGNALED(wait_for(writer)));
  REQUIRE(fs::exists(dir / "hot.sqlite-journal"));
  CHECK_THROWS_WITH(ResultStore::read_only(dir / "hot.sqlite"),
                    Contains("hot.sqlite: holds a write left unfinished by a killed process"));
  { ResultStore store(dir / "hot.sqlite", identity_of(spec), "spec.toml"); }
  CHECK(ResultStore::read_only(dir / "hot.sqlite").records().empty());
  fs::remove(dir / "hot.sqlite");
  // A missing file is refused and not created.
  CHECK_THROWS_WITH(ResultStore::read_only(dir / "none.sqlite"),
                    Contains("none.sqlite: no such file"));
  CHECK_FALSE(fs::exists(dir / "none.sqlite"));
  CHECK_THROWS_WITH(ResultStore::read_only(dir), Contains("not a regular file"));
  std::ofstream(dir / "text.sqlite") << "not a database, but long enough to be read as one....";
  CHECK_THROWS_WITH(ResultStore::read_only(dir / "text.sqlite"),
                    Contains("text.sqlite: not the results of rmpc campaign"));
  std::ofstream(dir / "empty.sqlite").flush();
  CHECK_THROWS_WITH(ResultStore::read_only(dir / "empty.sqlite"),
                    Contains("empty.sqlite: not the results of rmpc campaign"));
  // A store whose runs table lacks a figure (an older layout) is refused before it is read.
  fs::copy_file(dir / "r.sqlite", dir / "old.sqlite");
  sql(dir / "old.sqlite", "ALTER TABLE runs DROP COLUMN rms_jerk");
  CHECK_THROWS_WITH(
      ResultStore::read_only(dir / "old.sqlite"),
      Contains("old.sqlite: not the results of rmpc campaign (no such column: rms_jerk)"));
  sql(dir / "other.sqlite", "CREATE TABLE campaign (x INTEGER); CREATE TABLE runs (y INTEGER)");
  CHECK_THROWS_WITH(ResultStore::read_only(dir / "other.sqlite"),
                    Contains("other.sqlite: not the results of rmpc campaign"));
  fs::remove_all(dir);
}

TEST_CASE("a stored campaign's spec is parsed again and checked against the files on disk") {
  const fs::path dir = temp_dir("stored_spec");
  const fs::path base = copy_short_scenario(dir);
  fs::create_directories(dir / "campaigns");
  const fs::path spec_file = dir / "campaigns" / "spec.toml";
  std::string text = tiny_spec(1);
  text = replaced(text, "base = \"" + kShort + "\"", "base = \"../scenarios/short.toml\"");
  std::ofstream(spec_file) << text;
  const CampaignSpec spec = load_campaign_spec(spec_file);
  CampaignIdentity id = identity_of(spec);
  id.arm_fingerprint = rmpc::config::arm_fingerprint(spec.base.arm);
  { ResultStore store(dir / "r.sqlite", id, spec_file); }
  // The spec file itself may be gone: its text is stored; `base` resolves against its folder.
  fs::remove(spec_file);
  const CampaignSpec again = stored_campaign_spec(ResultStore::read_only(dir / "r.sqlite"));
  CHECK(again.text == spec.text);
  CHECK(again.base_file == base);
  CHECK(again.families.size() == 2);
  // Its runs are the spec's: family, controller and seed (3 only) each checked.
  std::vector<RunRecord> runs(1);
  runs[0].family = "late";
  runs[0].seed = 3;
  runs[0].controller = "ssm";
  CHECK_NOTHROW(check_stored_runs(again, runs, dir / "r.sqlite"));
  runs[0].family = kReferenceFamily;  // at the first seed only
  CHECK_NOTHROW(check_stored_runs(again, runs, dir / "r.sqlite"));
  for (const auto& [family, seed, controller] :
       {std::tuple<std::string, std::int64_t, std::string>{"walkers", 3, "ssm"},
        {kReferenceFamily, 4, "ssm"},
        {"late", 4, "ssm"},
        {"late", 2, "ssm"},
        {"late", 3, "mpc"}}) {
    runs[0].family = family;
    runs[0].seed = seed;
    runs[0].controller = controller;
    CHECK_THROWS_WITH(
        check_stored_runs(again, runs, dir / "r.sqlite"),
        Contains(fmt::format("r.sqlite: holds a run (family '{}', seed {}, "
                             "controller '{}') that is not one of its spec's",
                             family, seed, controller)) &&
            Contains("families crossings, late, seeds 3 to 3, controllers rmpc, ssm"));
  }
  // The base scenario changed: refused, naming it.
  const std::string base_text = rmpc_test::file_text(base);
  std::ofstream(base, std::ios::app) << "# changed\n";
  CHECK_THROWS_WITH(stored_campaign_spec(ResultStore::read_only(dir / "r.sqlite")),
                    Contains("the base scenario " + base.string() + " has changed"));
  std::ofstream(base) << base_text;
  // Its arm changed.
  const fs::path arm = dir / "arms" / "default-arm.toml";
  const std::string other_arm =
      replaced(rmpc_test::file_text(arm), "name = \"default-arm\"", "name = \"other\"");
  std::ofstream(arm) << other_arm;
  CHECK_THROWS_WITH(stored_campaign_spec(ResultStore::read_only(dir / "r.sqlite")),
                    Contains("the arm ") && Contains("default-arm.toml of the base scenario"));
  // The base scenario gone: the spec's own located error.
  fs::remove(base);
  CHECK_THROWS_WITH(stored_campaign_spec(ResultStore::read_only(dir / "r.sqlite")),
                    Contains("spec.toml:2: base: scenario file"));
  fs::remove_all(dir);
}

TEST_CASE("a campaign's run replays from --spec, --family and --seed with its stored figures") {
  const fs::path dir = temp_dir("replay");
  const fs::path spec_file = dir / "spec.toml";
  std::ofstream(spec_file) << tiny_spec(1);
  REQUIRE(wait_for(start_campaign(spec_file, dir / "r.sqlite", dir / "campaign.log")) == 0);
  const CampaignSpec spec = load_campaign_spec(spec_file);
  const std::vector<RunRecord> stored = ResultStore::read_only(dir / "r.sqlite").records();
  REQUIRE(stored.size() == 6);  // and the two reference runs
  for (const auto& [family, controller] : {std::pair<std::string, std::string>{"crossings", "rmpc"},
                                           {"late", "ssm"},
                                           {kReferenceFamily, "rmpc"}}) {
    INFO(family << " " << controller);
    const std::string run =
        fmt::format("--spec {} --family '{}' --seed 3", spec_file.string(), family);
    const fs::path csv = dir / (controller + ".csv");
    REQUIRE(
        rmpc_cli(fmt::format("simulate {} --controller {} --csv {}", run, controller, csv.string()),
                 dir)
            .code == 0);
    const Family& f = family == kReferenceFamily ? reference_family()
                      : family == "late"         ? spec.families[1]
                                                 : spec.families[0];
    const rmpc::sim::Scenario sc = run_scenario(spec, f, 3);
    const RunRecord replay = make_record(family, 3, rmpc::report::load_report_run(csv, sc).run, sc,
                                         spec.assumed_max_speed);
    // Copies: clang before 16 cannot capture a structured binding.
    const std::string family_name = family, controller_name = controller;
    const auto row = std::find_if(stored.begin(), stored.end(), [&](const RunRecord& r) {
      return r.family == family_name && r.seed == 3 && r.controller == controller_name;
    });
    REQUIRE(row != stored.end());
    // Every figure the run's file gives: exactly, but for the times the reader rebuilds from the
    // samples (k dt against the simulator's running sum).
    for (const char* name : {"objects",
                             "fastest",
                             "beyond_assumed_speed",
                             "done",
                             "completion_time",
                             "cycles_done",
                             "simulated_time",
                             "samples",
                             "min_clearance",
                             "collisions",
                             "struck_while_stopped",
                             "time_stopped",
                             "stops",
                             "time_rmpc",
                             "solves",
                             "iterations_total",
                             "iterations_median",
                             "iterations_p99",
                             "iterations_max",
                             "fallbacks",
                             "rms_jerk",
                             "vertical_reversals"}) {
      const auto c = std::find_if(run_columns().begin(), run_columns().end(),
                                  [&](const RunColumn& x) { return std::string(x.name) == name; });
      REQUIRE(c != run_columns().end());
      INFO(name);
      if (const auto* l = std::get_if<long RunRecord::*>(&c->field)) {
        CHECK(replay.**l == (*row).**l);
      } else {
        const double a = replay.*std::get<double RunRecord::*>(c->field),
                     b = (*row).*std::get<double RunRecord::*>(c->field);
        const bool rebuilt =
            std::string(name) == "completion_time" || std::string(name) == "simulated_time";
        if (std::isnan(b))
          CHECK(std::isnan(a));
        else if (rebuilt)
          CHECK(a == Approx(b).margin(1e-9));
        else
          CHECK(a == b);
      }
    }
    // Its run report and its validation take the replay, and refuse it for another family.
    CHECK(rmpc_cli(fmt::format("report {} --run {} --out {}", run, csv.string(),
                               (dir / (controller + ".html")).string()),
                   dir)
              .code == 0);
    CHECK(fs::exists(dir / (controller + ".html")));
    CHECK(rmpc_cli(fmt::format("validate {} --run {}", run, csv.string()), dir).code == 0);
    const std::string other = family == "late" ? "crossings" : "late";
    const std::string wrong = fmt::format("--spec {} --family {} --seed 3 --run {}",
                                          spec_file.string(), other, csv.string());
    for (const std::string& command :
         {fmt::format("report {} --out {}", wrong, (dir / "wrong.html").string()),
          fmt::format("validate {}", wrong)}) {
      const Exit e = rmpc_cli(command, dir);
      CHECK(e.code == 1);
      CHECK_THAT(e.err, Contains(fmt::format("a run of scenario 'short/{}/3', not of 'short/{}/3'",
                                             family, other)));
    }
    CHECK_FALSE(fs::exists(dir / "wrong.html"));
  }
  // The command lines that name no single run of the spec.
  const std::string spec_flag = "--spec " + spec_file.string();
  Exit e = rmpc_cli("simulate " + spec_flag + " --family walkers --seed 3 --controller ssm", dir);
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("--family 'walkers' is not a family of " + spec_file.string() +
                             "; its families: crossings, late"));
  e = rmpc_cli("simulate " + spec_flag + " --family late --controller ssm", dir);
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("--spec needs --seed S"));
  e = rmpc_cli("simulate " + spec_flag + " --seed 3 --controller ssm", dir);
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("--spec needs --family NAME"));
  e = rmpc_cli("simulate --scenario " + kShort + " " + spec_flag +
                   " --family late --seed 3 --controller ssm",
               dir);
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("give either --scenario FILE or --spec FILE"));
  e = rmpc_cli("simulate --scenario " + kShort + " --family late --controller ssm", dir);
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("--family needs --spec"));
  e = rmpc_cli("validate --scenario " + kShort + " --seed 3 --controller ssm", dir);
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("--seed goes with --spec here"));
  fs::remove_all(dir);
}

namespace {

// Processes that keep both cores busy until killed.
std::vector<pid_t> start_load(int processes) {
  std::vector<pid_t> pids;
  for (int i = 0; i < processes; ++i) {
    const pid_t pid = fork();
    if (pid == 0)
      for (std::atomic<unsigned long> x{0};;) x.fetch_add(1, std::memory_order_relaxed);
    pids.push_back(pid);
  }
  return pids;
}

}  // namespace

TEST_CASE("a campaign stores the same rows on 2 threads, 2 MPI ranks and under a load") {
  const fs::path dir = temp_dir("ranks");
  const fs::path spec = dir / "spec.toml";
  std::ofstream(spec) << tiny_spec(3);  // 14 runs
  REQUIRE(wait_for(start(campaign_command(spec, dir / "threads.sqlite", 2), dir / "t.log")) == 0);
  const std::vector<std::string> rows = stored_rows(dir / "threads.sqlite");
  REQUIRE(rows.size() == 14);
  {
    // Two more processes than cores, spinning: the runs take longer, their rows stay the same.
    const std::vector<pid_t> load =
        start_load(static_cast<int>(std::thread::hardware_concurrency()) + 2);
    const int status =
        wait_for(start(campaign_command(spec, dir / "load.sqlite", 2), dir / "l.log"));
    for (const pid_t p : load) kill(p, SIGKILL);
    for (const pid_t p : load) wait_for(p);
    REQUIRE(status == 0);
    CHECK(stored_rows(dir / "load.sqlite") == rows);
  }
#ifdef RMPC_MPIEXEC
  std::vector<std::string> mpi = {RMPC_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np",
                                  "2"};
  for (const std::string& a : campaign_command(spec, dir / "ranks.sqlite", 1)) mpi.push_back(a);
  const int status = wait_for(start(mpi, dir / "m.log"));
  std::ifstream log(dir / "m.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  INFO(text);
  REQUIRE(status == 0);
  CHECK_THAT(text, Contains("on 2 MPI ranks x 1 worker per rank"));
  CHECK(stored_rows(dir / "ranks.sqlite") == rows);
  // Started again, the ranks find nothing to do.
  REQUIRE(wait_for(start(mpi, dir / "m2.log")) == 0);
  std::ifstream again(dir / "m2.log");
  CHECK_THAT(std::string((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>()),
             Contains("ran 0 runs"));
#endif
  fs::remove_all(dir);
}
