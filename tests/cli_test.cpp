// The command lines of rmpc and rmpc-codegen: every numeric flag within its named range (exit
// code 2, the flag and the range in the message), configuration files that are not regular files
// refused, and outputs written all or nothing (a failed command leaves the older files
// byte-identical and no temporary).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "file_text.h"
#include "scratch_dir.h"

#if defined(__has_feature)
#define RMPC_HAS_ASAN __has_feature(address_sanitizer)
#else
#define RMPC_HAS_ASAN 0
#endif

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const fs::path kSource(RMPC_SOURCE_DIR);
const fs::path kShort = kSource / "examples" / "scenarios" / "short.toml";
const fs::path kArm = kSource / "examples" / "arms" / "default-arm.toml";

fs::path work_dir(const std::string& name) {
  return rmpc_test::scratch_dir("cli_test", name);
}

// The names in dir, to tell that nothing was added (no temporary either).
std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

struct Result {
  int code = -1;
  std::string err;
  std::string out;
};

// Runs a program with a time limit, so that a hang fails the test instead of stalling it; the
// shell runs `before` first.
Result run(const std::string& program, const std::string& args, const std::string& before = "") {
  static const fs::path log = rmpc_test::scratch_dir("cli_test", "log") / "stderr.txt";
  static const fs::path out = log.parent_path() / "stdout.txt";
  const std::string command =
      before + "timeout 120 " + program + " " + args + " >" + out.string() + " 2>" + log.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, rmpc_test::file_text(log),
          rmpc_test::file_text(out)};
}
Result rmpc(const std::string& args) {
  return run(RMPC_BINARY, args);
}
Result codegen(const std::string& args, const std::string& before = "") {
  return run(RMPC_CODEGEN_BINARY, args, before);
}

// A run of the short scenario by the baseline (no solver package needed), made once.
const fs::path& short_run() {
  static const fs::path csv = [] {
    const fs::path dir = work_dir("short_run");
    const Result r = rmpc("simulate --scenario " + kShort.string() + " --controller ssm --csv " +
                          (dir / "run.csv").string());
    REQUIRE(r.code == 0);
    return dir / "run.csv";
  }();
  return csv;
}

}  // namespace

TEST_CASE("--seed is an unsigned 64-bit integer: a negative one is refused, not 'no seed'") {
  const std::string simulate = "simulate --scenario " + kShort.string() + " --controller ssm";
  for (const char* bad : {"-1", "-0", "18446744073709551616", "1.5", "x"}) {
    const Result r = rmpc(simulate + " --seed " + bad);
    CHECK(r.code == 2);
    CHECK_THAT(r.err,
               Contains(std::string("--seed needs an integer in [0, 18446744073709551615], got '") +
                        bad + "'"));
  }
  const Result r = rmpc("compare --scenario " + kShort.string() + " --seed 3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--seed needs --batch"));
}

TEST_CASE("--batch is in [1, kMaxBatch]: 0 runs nothing, a huge one does not hang") {
  const std::string compare = "compare --scenario " + kShort.string() + " --batch ";
  for (const char* bad : {"0", "-3", "100001", "9223372036854775807"}) {
    const Result r = rmpc(compare + bad);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(std::string("--batch ") + bad +
                               " is outside the allowed range [1, 100000]"));
  }
  const Result r = rmpc(compare + "99999999999999999999");
  CHECK(r.code == 2);
  CHECK_THAT(r.err,
             Contains("--batch needs an integer in [1, 100000], got '99999999999999999999'"));
  // The seeds of a batch fit 64 bits.
  const fs::path random = kSource / "examples" / "scenarios" / "random.toml";
  const Result last =
      rmpc("compare --scenario " + random.string() + " --batch 3 --seed 18446744073709551614");
  CHECK(last.code == 2);
  CHECK_THAT(last.err, Contains("give --seed in [0, 18446744073709551613]"));
}

TEST_CASE("validate's actuator parameters and tolerances have physical ranges") {
  const std::string sweep = "validate --scenario " + kShort.string() + " --sweep ";
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c : {
           Case{"--tau 1e-300", "--tau 1e-300 is outside the allowed range [0.001, 10] s"},
           Case{"--tau 0", "--tau 0 is outside the allowed range [0.001, 10] s"},
           Case{"--omega 1e6", "--omega 1000000 is outside the allowed range [0.1, 1000] rad/s"},
           Case{"--zeta -1", "--zeta -1 is outside the allowed range [0.01, 10]"},
           Case{"--accel-max 1e300", "--accel-max 1e+300 is outside the allowed range"},
           Case{"--rtol 1e-300", "--rtol 1e-300 is outside the allowed range [1e-12, 0.1]"},
           Case{"--atol 1e300", "--atol 1e+300 is outside the allowed range [1e-15, 1]"},
           Case{"--dense-points 0", "--dense-points 0 is outside the allowed range [1, 10000]"},
           Case{"--tau nan", "--tau needs a number, got 'nan'"},
       }) {
    const Result r = rmpc(sweep + c.args);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(c.message));
  }
  // A parameter of another actuator model would silently change nothing.
  const Result r = rmpc("validate --scenario " + kShort.string() + " --run " +
                        short_run().string() + " --tau 0.2");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--tau is a parameter of --actuator lag, not of zoh"));
}

TEST_CASE(
    "validate bounds its dense points before it starts; out of memory says what it was doing") {
  const std::string validate =
      "validate --scenario " + kShort.string() + " --run " + short_run().string();
  // 245 samples x 10000 points fit the limit of dense points, not 150 MB of address space.
#if defined(__SANITIZE_ADDRESS__) || RMPC_HAS_ASAN
  WARN("skipped: the address sanitizer needs more address space than the limit set here");
#else
  const Result r = run(RMPC_BINARY, validate + " --dense-points 10000", "ulimit -v 150000; ");
  CHECK(r.code == 1);
  CHECK_THAT(r.err,
             Contains("rmpc validate: out of memory while replaying 245 samples through CVODE"));
#endif
}

TEST_CASE("report --at is within [0, the run's length]") {
  const fs::path dir = work_dir("report_at");
  const std::string report = "report --scenario " + kShort.string() + " --run " +
                             short_run().string() + " --out " + (dir / "r.html").string();
  Result r = rmpc(report + " --at -5");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--at -5 is outside the allowed range [0, 86400] s"));
  r = rmpc(report + " --at 500");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--at 500 is outside the run's length [0, "));
  CHECK_THAT(r.err, Contains(short_run().string()));
  CHECK(names(dir).empty());
  REQUIRE(rmpc(report + " --at 1").code == 0);
  CHECK(names(dir) == std::set<std::string>{"r.html"});
}

TEST_CASE("simulate --csv writes the run, its plans and its events all or none") {
  const fs::path dir = work_dir("simulate_csv");
  const std::string simulate = "simulate --scenario " + kShort.string() +
                               " --controller ssm --csv " + (dir / "run.csv").string();
  rmpc_test::write_file_text(dir / "run.csv", "an older run");
  fs::create_directories(dir / "run.plan.csv" / "inside");  // the plans cannot be written
  const Result r = rmpc(simulate);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains((dir / "run.plan.csv").string()));
  CHECK(rmpc_test::file_text(dir / "run.csv") == "an older run");
  CHECK(names(dir) == std::set<std::string>{"run.csv", "run.plan.csv"});
  fs::remove_all(dir / "run.plan.csv");
  REQUIRE(rmpc(simulate).code == 0);
  CHECK(rmpc_test::file_text(dir / "run.csv") != "an older run");
  CHECK(names(dir) == std::set<std::string>{"run.csv", "run.events.csv", "run.plan.csv"});
}

TEST_CASE("simulate says when speed_factor makes the objects faster than Z assumes") {
  const fs::path spec = kSource / "examples" / "campaigns" / "faults.toml";
  const std::string simulate = "simulate --spec " + spec.string() + " --seed 1 --controller ssm";
  const Result fast = rmpc(simulate + " --family fast");
  REQUIRE(fast.code == 0);
  CHECK_THAT(fast.out, Contains("the objects move 2.5 times as fast as the scenario gives "
                                "([faults] speed_factor): beyond what Z and the controllers "
                                "assume"));
  const Result none = rmpc(simulate + " --family none");
  REQUIRE(none.code == 0);
  CHECK_THAT(none.out, Contains("robust invariant set Z"));
  CHECK_THAT(none.out, !Contains("speed_factor"));
}

namespace {

// The number of seconds after `label` in a command's output ("label 12.30 s"); NaN if absent.
double seconds_after(const std::string& out, const std::string& label) {
  const auto at = out.find(label);
  if (at == std::string::npos) return std::nan("");
  return std::stod(out.substr(at + label.size()));
}

}  // namespace

TEST_CASE("simulate and compare print the time lost against the task with no objects") {
  const Result one = rmpc("simulate --scenario " + kShort.string() + " --controller ssm");
  REQUIRE(one.code == 0);
  const double done = seconds_after(one.out, "completion time ");
  const double alone = seconds_after(one.out, "completion time with no objects: ");
  CHECK_THAT(one.out, Contains("(the scenario's objects removed)"));
  REQUIRE(alone > 0.0);
  CHECK(alone < done);  // the baseline slows for short.toml's two walkers
  CHECK(seconds_after(one.out, "time lost to the objects: ") == Approx(done - alone).margin(0.01));

  const Result pair = rmpc("compare --scenario " + kShort.string());
  REQUIRE(pair.code == 0);
  CHECK_THAT(pair.out, Contains("completion time with no objects rmpc/ssm: "));
  CHECK(seconds_after(pair.out, "completion time with no objects rmpc/ssm: ") == Approx(alone));
  const auto lost_at = pair.out.find("time lost to the objects rmpc/ssm: ");
  REQUIRE(lost_at != std::string::npos);
  double lost_rmpc = 0.0, lost_ssm = 0.0;
  REQUIRE(std::sscanf(pair.out.c_str() + lost_at,
                      "time lost to the objects rmpc/ssm: %lf s / %lf s", &lost_rmpc,
                      &lost_ssm) == 2);
  CHECK(lost_ssm == Approx(done - alone).margin(0.01));
  if (lost_ssm >= 5.0)
    CHECK(seconds_after(pair.out, "time lost rmpc/ssm: ") ==
          Approx(lost_rmpc / lost_ssm).margin(1e-3));
  else
    CHECK_THAT(pair.out, Contains("time lost rmpc/ssm: - (the baseline lost less than 5 s)"));

  const fs::path random = kSource / "examples" / "scenarios" / "random.toml";
  const Result batch = rmpc("compare --scenario " + random.string() + " --batch 2 --seed 1");
  REQUIRE(batch.code == 0);
  for (const char* row : {"completion time with no objects", "time lost to the objects median",
                          "time lost to the objects worst"})
    CHECK_THAT(batch.out, Contains(row));
  CHECK_THAT(batch.out, Contains("in which the baseline lost 5 s or more") ||
                            Contains("no scenario in which the baseline lost 5 s or more"));
}

TEST_CASE("compare --csv-dir writes both controllers' files all or none") {
  const fs::path dir = work_dir("compare_csv");
  for (const char* f : {"rmpc.csv", "rmpc.plan.csv", "ssm.csv"})
    rmpc_test::write_file_text(dir / f, "older");
  fs::create_directories(dir / "ssm.plan.csv" / "inside");  // the baseline's plans cannot go
  const std::string compare =
      "compare --scenario " + kShort.string() + " --csv-dir " + dir.string();
  const Result r = rmpc(compare);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains((dir / "ssm.plan.csv").string() + ": cannot write the file"));
  for (const char* f : {"rmpc.csv", "rmpc.plan.csv", "ssm.csv"})
    CHECK(rmpc_test::file_text(dir / f) == "older");
  CHECK(names(dir) ==
        std::set<std::string>{"rmpc.csv", "rmpc.plan.csv", "ssm.csv", "ssm.plan.csv"});
  // Into directories it makes.
  REQUIRE(rmpc(compare + "/fresh/deeper").code == 0);
  CHECK(names(dir / "fresh" / "deeper") == std::set<std::string>{"rmpc.csv", "rmpc.events.csv",
                                                                 "rmpc.plan.csv", "ssm.csv",
                                                                 "ssm.events.csv", "ssm.plan.csv"});
}

TEST_CASE("rmpc-codegen: --horizon in [1, kMaxHorizon], --config a regular file") {
  const fs::path dir = work_dir("codegen_flags");
  const std::string base = "--config " + kArm.string() + " --out " + (dir / "out").string();
  for (const char* bad : {"0", "100000", "-1"}) {
    const Result r = codegen(base + " --horizon " + bad);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(std::string("--horizon ") + bad +
                               " is outside the allowed range [1, 1000]"));
  }
  Result r = codegen(base + " --horizon 1e3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--horizon needs an integer in [1, 1000], got '1e3'"));
  // /dev/zero would be read forever.
  r = codegen("--config /dev/zero --out " + (dir / "out").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("/dev/zero") && Contains("not a regular file"));
  r = codegen("--config " + dir.string() + " --out " + (dir / "out").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("is a directory"));
  CHECK(names(dir).empty());  // no output directory either
}

TEST_CASE("rmpc-codegen out of memory says what it was generating and writes nothing") {
#if defined(__SANITIZE_ADDRESS__) || RMPC_HAS_ASAN
  WARN("skipped: the address sanitizer needs more address space than the limit set here");
#else
  const fs::path dir = work_dir("codegen_memory");
  const Result r =
      codegen("--config " + kArm.string() + " --horizon 1000 --out " + (dir / "out").string(),
              "ulimit -v 50000; ");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("rmpc-codegen: out of memory while generating the 1000-stage "
                             "problem default_arm_n1000"));
  CHECK(names(dir).empty());
#endif
}

TEST_CASE("rmpc-codegen writes the .c and the .h both or neither") {
  const fs::path dir = work_dir("codegen_pair");
  const std::string args =
      "--config " + kArm.string() + " --horizon 1 --name pkg --out " + dir.string();
  REQUIRE(codegen(args).code == 0);
  const std::string old_h = rmpc_test::file_text(dir / "pkg.h");
  // Another package under the same name, whose .c cannot be written.
  fs::remove(dir / "pkg.c");
  fs::create_directories(dir / "pkg.c" / "inside");
  const Result r = codegen(args + " --real float");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains((dir / "pkg.c").string()));
  CHECK(rmpc_test::file_text(dir / "pkg.h") == old_h);
  CHECK(names(dir) == std::set<std::string>{"pkg.c", "pkg.h"});
}

TEST_CASE("each subcommand's --help prints its own options, defaults and an example only") {
  const std::vector<std::string> commands = {"simulate", "compare", "validate", "report",
                                             "campaign"};
  for (const std::string& name : commands) {
    INFO(name);
    const Result r = rmpc(name + " --help");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Contains("usage:\n  rmpc " + name + " --"));
    CHECK_THAT(r.out, Contains("example:\n  rmpc " + name + " --"));
    for (const std::string& other : commands)
      if (other != name) CHECK_THAT(r.out, !Contains("\n  rmpc " + other + " --"));
    // Wherever --help is, and whatever else is given.
    CHECK(rmpc(name + " --bogus 1 -h").out == r.out);
  }
  CHECK_THAT(rmpc("simulate --help").out, Contains("[--seed S]"));
  CHECK_THAT(rmpc("validate --help").out, Contains("--tau S (0.1; [0.001, 10])"));
  // The program's own usage still lists them all.
  const Result all = rmpc("--help");
  CHECK(all.code == 0);
  for (const std::string& name : commands) CHECK_THAT(all.out, Contains("rmpc " + name + " --"));
}

TEST_CASE("--version: both tools print the project's version and the commit") {
  for (const std::string& tool : {std::string(RMPC_BINARY), std::string(RMPC_CODEGEN_BINARY)}) {
    INFO(tool);
    const Result r = run(tool, "--version");
    CHECK(r.code == 0);
    const std::string name = fs::path(tool).filename().string();
    CHECK_THAT(r.out, Contains(name + " " RMPC_EXPECTED_VERSION " (commit "));
    const std::size_t at = r.out.find("(commit ");
    REQUIRE(at != std::string::npos);
    const std::string commit = r.out.substr(at + 8, r.out.find(')', at) - at - 8);
    const bool hex =
        !commit.empty() && commit.find_first_not_of("0123456789abcdef") == std::string::npos;
    CHECK((hex || commit == "unknown"));
  }
}

TEST_CASE("the first run that builds a solver package says so and where it is cached") {
  const fs::path cache = work_dir("first_build_cache");
  const std::string env = "RMPC_CACHE_DIR=" + cache.string() + " ";
  const std::string args = "simulate --scenario " + kShort.string() + " --controller rmpc";
  const Result first = run(RMPC_BINARY, args, env);
  REQUIRE(first.code == 0);
  CHECK_THAT(first.err, Contains("rmpc: building the solver package default_arm_whole_n"));
  CHECK_THAT(first.err, Contains("(first use of this arm and horizon), cached in " +
                                 cache.string() + "/default_arm_whole_n"));
  const Result again = run(RMPC_BINARY, args, env);
  REQUIRE(again.code == 0);
  CHECK_THAT(again.err, !Contains("building the solver package"));
}

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("compare and campaign announce a package's first build too, once, not per run") {
  const std::string building = "rmpc: building the solver package default_arm_whole_n";
  SECTION("compare") {
    const fs::path cache = work_dir("first_build_compare");
    const Result r =
        run(RMPC_BINARY,
            "compare --scenario " + (kSource / "examples/scenarios/random.toml").string() +
                " --batch 2 --seed 3",
            "RMPC_CACHE_DIR=" + cache.string() + " ");
    REQUIRE(r.code == 0);
    CHECK(count(r.err, building) == 1);
    CHECK_THAT(r.err, Contains("cached in " + cache.string() + "/default_arm_whole_n"));
  }
  SECTION("campaign") {
    const fs::path dir = work_dir("first_build_campaign");
    rmpc_test::write_file_text(dir / "small.toml",
                               "name = \"small\"\nbase = \"" + kShort.string() +
                                   "\"\nfirst_seed = 1\nseeds = 2\ncontrollers = [\"rmpc\"]\n\n"
                                   "[[families]]\nname = \"standing\"\nkind = \"standing\"\n"
                                   "count = [1, 1]\nstart = [0.0, 5.0]\nradius = [0.2, 0.3]\n"
                                   "height = [1.6, 2.0]\nnear = [\"path\"]\n"
                                   "distance = [0.5, 1.0]\nduration = [5.0, 10.0]\n");
    const std::string args = "campaign --spec " + (dir / "small.toml").string() + " --out " +
                             (dir / "store").string() + " --workers 2";
    const std::string env = "RMPC_CACHE_DIR=" + (dir / "cache").string() + " ";
    const Result first = run(RMPC_BINARY, args, env);
    INFO(first.err);
    REQUIRE(first.code == 0);
    CHECK(count(first.err, building) == 1);
    CHECK_THAT(first.err,
               Contains("cached in " + (dir / "cache").string() + "/default_arm_whole_n"));
    fs::remove_all(dir / "store");
    const Result again = run(RMPC_BINARY, args, env);
    REQUIRE(again.code == 0);
    CHECK(count(again.err, building) == 0);
  }
}
