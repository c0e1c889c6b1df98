// Run, plan and column files read back as data a program wrote: a valid run of the short
// scenario is written once by the simulator, then changed one thing at a time; every change is
// refused with the file, the line, the column or key and the text named.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rmpc/config/plausible_range.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/csv_columns.h"
#include "rmpc/sim/plan_csv.h"
#include "rmpc/sim/run_cell_ranges.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_matches.h"
#include "rmpc/sim/simulator.h"
#include "scratch_dir.h"

using Catch::Matchers::Contains;
using rmpc::sim::RunResult;

namespace {

const std::filesystem::path kSource(RMPC_SOURCE_DIR);

const std::filesystem::path& work_dir() {
  static const std::filesystem::path d = rmpc_test::scratch_dir("run_csv_test");
  return d;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

std::vector<std::string> cells_of(const std::string& line, char sep = ',') {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string c; std::getline(in, c, sep);) cells.push_back(c);
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

std::string joined_cells(const std::vector<std::string>& cells, const std::string& sep = ",") {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? sep : "") + cells[i];
  return line;
}

// A run of the short scenario by the SSM baseline (no solver package needed), with plans of
// three steps at samples 10, 11, 12 and 40 added as the RMPC would report them (with their solves).
struct GoodRun {
  rmpc::sim::Scenario sc;
  RunResult run;
  std::filesystem::path file;
  std::string text, plan_text;
  std::vector<std::string> lines;
};

const GoodRun& good() {
  static const GoodRun run = [] {
    GoodRun g;
    g.sc = rmpc::sim::load_scenario(kSource / "examples" / "scenarios" / "short.toml");
    rmpc::control::SsmController ssm(
        g.sc.arm, rmpc::control::NominalTrajectory(g.sc.arm, g.sc.task), g.sc.ssm);
    g.run = rmpc::sim::Simulator(g.sc).run(ssm);
    for (std::size_t k : {10, 11, 12, 40}) {
      rmpc::sim::PlanRecord plan{k, {}};
      g.run.samples[k].solved = true;
      g.run.samples[k].iterations = 5;
      for (int j = 1; j <= 3; ++j)
        plan.p4.push_back(g.run.samples[k].p4 + Eigen::Vector3d(0.01 * j, 0.0, 0.0));
      g.run.plans.push_back(plan);
    }
    g.file = work_dir() / "good.csv";
    rmpc::sim::write_run_csv(g.file, g.run);
    rmpc::sim::write_plan_csv(rmpc::sim::plan_csv_path(g.file), g.run);
    g.text = read(g.file);
    g.plan_text = read(rmpc::sim::plan_csv_path(g.file));
    g.lines = lines_of(g.text);
    return g;
  }();
  return run;
}

const std::filesystem::path kBad = work_dir() / "bad.csv";

// read_run_csv's error for a run file of `text`, or "no error".
std::string run_error(const std::string& text) {
  write(kBad, text);
  try {
    rmpc::sim::read_run_csv(kBad);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

// The good run with line `line` (1-based) replaced.
std::string with_line(int line, const std::string& replacement) {
  std::vector<std::string> lines = good().lines;
  lines.at(static_cast<std::size_t>(line - 1)) = replacement;
  return joined(lines);
}

// The good run with the cell of `column` on line `line` set to `value`.
std::string with_cell(int line, const std::string& column, const std::string& value) {
  const std::vector<std::string> header = cells_of(good().lines[1]);
  const auto c =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  REQUIRE(c < header.size());
  std::vector<std::string> cells = cells_of(good().lines.at(static_cast<std::size_t>(line - 1)));
  cells.at(c) = value;
  return with_line(line, joined_cells(cells));
}

// The good run with the first line's `key` set to `value` (removed when value is empty, added
// at the end when absent).
std::string with_meta(const std::string& key, const std::string& value, bool remove = false) {
  const std::string prefix = "# rmpc run: ";
  std::vector<std::string> fields = cells_of(good().lines[0].substr(prefix.size()), ';');
  bool found = false;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::string& f = fields[i];
    const std::string k =
        f.substr(f.find_first_not_of(' '), f.find('=') - f.find_first_not_of(' '));
    if (k != key) continue;
    found = true;
    f = (i ? " " : "") + key + "=" + value;
    if (remove) fields.erase(fields.begin() + static_cast<std::ptrdiff_t>(i));
    break;
  }
  if (!found) fields.push_back(" " + key + "=" + value);
  return with_line(1, prefix + joined_cells(fields, ";"));
}

// What the error names for line `line`: "<file>:<line>: ".
std::string at(int line) {
  return kBad.string() + ":" + std::to_string(line) + ": ";
}

int late_row() {
  return static_cast<int>(good().lines.size()) - 3;
}

}  // namespace

TEST_CASE("a run reads back what the writer wrote, with its sample count") {
  const GoodRun& g = good();
  REQUIRE(g.run.samples.size() > 50);
  CHECK_THAT(g.lines[0],
             Contains(fmt::format("; seed=1; samples={}; done=", g.run.samples.size())));
  const RunResult back = rmpc::sim::read_run_csv(g.file);
  CHECK(back.file == g.file);
  CHECK(back.controller == "ssm");
  REQUIRE(back.samples.size() == g.run.samples.size());
  for (std::size_t k = 0; k < back.samples.size(); ++k) {
    CHECK(back.samples[k].t == g.run.samples[k].t);
    CHECK(back.samples[k].x == g.run.samples[k].x);
    CHECK(back.samples[k].clearance == g.run.samples[k].clearance);
  }
  CHECK(back.summary.min_clearance == g.run.summary.min_clearance);
  CHECK(back.objects.size() == g.run.objects.size());
  CHECK(run_error(g.text) == "no error");
  // Line ends of another system read the same.
  std::string crlf;
  for (const std::string& l : g.lines) crlf += l + "\r\n";
  CHECK(run_error(crlf) == "no error");
}

TEST_CASE("a bad cell of a late row names the file, the line, the column and the text") {
  const int line = late_row();
  for (const std::string bad : {"1e999", "", "0x1p3", "nan", "inf", "-inf", "1,5", "0.1x"}) {
    INFO(bad);
    CHECK_THAT(run_error(with_cell(line, "u_alpha", bad)),
               Contains(at(line) + "column u_alpha: '" + bad.substr(0, bad.find(',')) + "'") ||
                   Contains(at(line) + "26 values"));
  }
  CHECK_THAT(run_error(with_cell(line, "u_alpha", "1e999")), Contains("not a finite number"));
  CHECK_THAT(run_error(with_cell(line, "u_alpha", "nan")), Contains("not a finite number"));
  CHECK_THAT(run_error(with_cell(line, "u_alpha", "0x1p3")), Contains("is not a number"));
  for (const std::string bad : {"2", "yes", "", "-0", "1.0"}) {
    CHECK_THAT(run_error(with_cell(line, "fallback", bad)),
               Contains(at(line) + "column fallback: '" + bad + "' is not 0 or 1"));
    CHECK_THAT(run_error(with_cell(line, "obj1_present", bad)),
               Contains(at(line) + "column obj1_present: '" + bad + "' is not 0 or 1"));
  }
  CHECK_THAT(run_error(with_cell(line, "mode", "dancing")),
             Contains(at(line) + "column mode: unknown mode 'dancing'"));
  CHECK_THAT(run_error(with_cell(line, "alpha", std::string(1000, '7') + "\x01")),
             Contains("column alpha: '7777") && Contains("...'") && !Contains("\x01"));
}

TEST_CASE("every cell of a row is in its plausible range") {
  const int line = late_row();
  const auto refused = [&](const std::string& column, const std::string& value,
                           const std::string& why) {
    INFO(column << " = " << value);
    CHECK_THAT(run_error(with_cell(line, column, value)),
               Contains(at(line) + "column " + column + ": '" + value + "' " + why));
  };
  refused("alpha", "100",
          "is outside the plausible range [-12.566370614359172, 12.566370614359172] rad");
  refused("theta", "-13", "is outside the plausible range");
  refused("u_beta", "1000", "is outside the plausible range [-100, 100] rad/s");
  refused("p4z", "1e4", "is outside the plausible range [-1000, 1000] m");
  refused("solve_ms", "-1", "is outside the plausible range [0, 86400000] ms");
  refused("iterations", "-1", "is not an integer in [0, 2147483647]");
  refused("iterations", "2.5", "is not an integer");
  refused("iterations", "1e3", "is not an integer");
  refused("clearance", "nan", "is not a finite number, expected one in [-200, 3458000] m, or inf");
  refused("clearance", "-inf", "is not a finite number, expected one in [-200, 3458000] m, or inf");
  refused("clearance", "-500", "is outside the plausible range");
  refused("obj0_x", "1e300", "is outside the plausible range");
  refused("obj0_h", "-1", "is outside the plausible range (0, 100] m");
  refused("obj0_h", "inf", "is not a finite number");
  refused("t", "nan", "is not a finite number");
  // What the writer writes where no object is present reads back.
  CHECK(run_error(with_cell(line, "clearance", "inf")).find("column clearance") ==
        std::string::npos);
}

TEST_CASE("the first line: every key once, known, with a valid value") {
  const auto refused = [](const std::string& text, const std::string& why) {
    CHECK_THAT(run_error(text), Contains(at(1) + why));
  };
  refused(with_meta("done", "2"), "key done: '2' is not 0 or 1");
  refused(with_meta("controller", "xyz"), "key controller: 'xyz' is not a controller of rmpc");
  refused(with_meta("dt", "0"), "key dt: '0' is outside the plausible range [0.001, 1] s");
  refused(with_meta("dt", "5e-324"), "key dt: '5e-324' is outside the plausible range");
  refused(with_meta("link_radius", "1e300"), "key link_radius: '1e300' is outside");
  refused(with_meta("cycles", "-1"), "key cycles: '-1' is not an integer in [0, 10000]");
  refused(with_meta("collisions", "1.5"), "key collisions: '1.5' is not an integer");
  refused(with_meta("struck_while_stopped", "-1"), "key struck_while_stopped: '-1' is not");
  refused(with_meta("unavoidable", "x"), "key unavoidable: 'x' is not");
  refused(with_meta("seed", "-1"), "key seed: '-1' is not an unsigned integer");
  refused(with_meta("min_clearance", "nan"), "key min_clearance: 'nan' is not a finite number");
  refused(with_meta("arm_fingerprint", "xyz"), "key arm_fingerprint: 'xyz' is not 16 hexadecimal");
  refused(with_meta("scenario", ""), "key scenario: empty");
  refused(with_meta("scenario", "sh\x01ort"),
          "key scenario: 'sh\\x01ort' holds a control character");
  refused(with_meta("samples", "0"), "key samples: '0' is not an integer in [1, 1000000]");
  refused(with_meta("colour", "red"), "unknown key 'colour' in the first line");
  // Why a run is not done: optional, never empty, and only for a run not done.
  REQUIRE(good().run.summary.task_done);
  refused(with_meta("unfinished", ""), "key unfinished: empty");
  CHECK_THAT(run_error(with_meta("unfinished", "time ran out")),
             Contains("the first line has done=1 and unfinished=time ran out"));
  {
    write(kBad, with_meta("unfinished", "blocked at the place by object 0 since 12.4 s"));
    // As written for a run not done: read back as it stands.
    std::string text = read(kBad);
    text.replace(text.find("done=1"), 6, "done=0");
    write(kBad, text);
    const RunResult back = rmpc::sim::read_run_csv(kBad);
    CHECK_FALSE(back.summary.task_done);
    CHECK(back.summary.unfinished == "blocked at the place by object 0 since 12.4 s");
  }
  refused(with_line(1, good().lines[0] + "; done=1"), "key done appears twice in the first line");
  refused(with_meta("arm", "", true), "the first line has no arm");
  refused(with_line(1, good().lines[0] + "; oops"), "'oops' is not key=value");
  // Separators are counted before the line is split: a line of them costs no memory.
  refused(with_line(1, good().lines[0] + std::string(100000, ';')),
          "100016 fields separated by ';', more than the 68 this line can have");
  CHECK_THAT(run_error(with_line(2, std::string(100000, ','))),
             Contains(at(2) + "100001 fields separated by ','"));
  CHECK_THAT(run_error(with_line(late_row(), std::string(100000, ','))),
             Contains(at(late_row()) + "100001 values, the header has 25 columns"));
  // A run of the former format has no sample count: it must be made again.
  refused(with_meta("samples", "", true),
          "the first line has no samples= (a run written by an older rmpc");
  // The seed is absent when no object was drawn.
  CHECK(run_error(with_meta("seed", "", true)) == "no error");
}

TEST_CASE("times go by the sample time, and the rows are as many as the first line says") {
  const GoodRun& g = good();
  const int line = late_row();
  std::vector<std::string> lines = g.lines;
  const auto k = static_cast<std::size_t>(line - 1);

  SECTION("a duplicated row") {
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(k), lines[k]);
    CHECK_THAT(run_error(joined(lines)),
               Contains(at(line + 1) + "column t: '") && Contains("repeats the time of the row"));
  }
  SECTION("two rows swapped") {
    std::swap(lines[k], lines[k - 1]);
    CHECK_THAT(run_error(joined(lines)),
               Contains(at(line - 1) + "column t: '") && Contains("is not the time of sample"));
  }
  SECTION("a row removed in the middle") {
    lines.erase(lines.begin() + 20);
    CHECK_THAT(run_error(joined(lines)),
               Contains(at(21) + "column t: '") && Contains("is not the time of sample 18, 1.8 s"));
  }
  SECTION("a time off the grid") {
    CHECK_THAT(run_error(with_cell(line, "t", "13.05")), Contains(at(line) + "column t: '13.05'"));
  }
  SECTION("rows removed at the end, the file cut at any row boundary") {
    for (const std::size_t keep : {lines.size() - 1, lines.size() - 10, std::size_t{3}}) {
      INFO(keep);
      CHECK_THAT(
          run_error(joined({lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(keep)})),
          Contains(kBad.string() + ": truncated: " + std::to_string(keep - 2) + " rows of the " +
                   std::to_string(g.run.samples.size()) + " samples"));
    }
    CHECK_THAT(run_error(joined({lines.begin(), lines.begin() + 2})), Contains("no samples"));
  }
  SECTION("the file cut in a line") {
    for (const std::size_t size : {g.text.size() - 1, g.text.size() / 2, std::size_t{300}}) {
      INFO(size);
      CHECK_THAT(run_error(g.text.substr(0, size)),
                 Contains(kBad.string() + ":") && Contains("truncated"));
    }
  }
  SECTION("a row added") {
    lines.push_back(lines.back());
    CHECK_THAT(run_error(joined(lines)),
               Contains(at(static_cast<int>(lines.size())) + "a row after the"));
  }
  SECTION("an empty line") {
    lines.insert(lines.begin() + 5, "");
    CHECK_THAT(run_error(joined(lines)), Contains(at(6) + "1 values, the header has 25 columns"));
  }
}

TEST_CASE("the outcome of the first line agrees with the rows") {
  const GoodRun& g = good();
  REQUIRE(g.run.summary.min_clearance > 0.0);
  CHECK_THAT(
      run_error(with_meta("min_clearance", "0.5")),
      Contains(kBad.string() + ": the first line's min_clearance=0.5 is not the rows' least"));
  CHECK_THAT(run_error(with_meta("collisions", "1")),
             Contains(kBad.string() + ": the first line has 1 contacts"));
}

TEST_CASE("a run file must be a regular file within the size limit") {
  CHECK_THROWS_WITH(rmpc::sim::read_run_csv("/dev/zero"),
                    Contains("/dev/zero: cannot read: not a regular file"));
  CHECK_THROWS_WITH(rmpc::sim::read_run_csv(work_dir()),
                    Contains(work_dir().string() + ": cannot read: is a directory"));
  CHECK_THROWS_WITH(rmpc::sim::read_run_csv(work_dir() / "none.csv"),
                    Contains("none.csv: cannot open"));
  const auto huge = work_dir() / "huge.csv";
  { std::ofstream touch(huge); }
  std::filesystem::resize_file(huge, rmpc::config::limits::kMaxRunBytes + 1);  // sparse
  CHECK_THROWS_WITH(rmpc::sim::read_run_csv(huge),
                    Contains("huge.csv: 536870913 bytes, larger than the limit of 536870912"));
  RunResult r = good().run;
  CHECK_THROWS_WITH(rmpc::sim::read_plan_csv(huge, r), Contains("larger than the limit"));
  CHECK_THROWS_WITH(rmpc::sim::read_plan_csv("/dev/zero", r), Contains("not a regular file"));
  CHECK_THROWS_WITH(rmpc::sim::read_csv_columns("/dev/zero", {}, "x"),
                    Contains("not a regular file"));
  std::filesystem::remove(huge);
}

namespace {

const std::filesystem::path kBadPlan = work_dir() / "bad.plan.csv";

// read_plan_csv's error for a plan file of `text` with the good run, or "no error".
std::string plan_error(const std::string& text, RunResult* out = nullptr) {
  write(kBadPlan, text);
  RunResult r = rmpc::sim::read_run_csv(good().file);
  try {
    rmpc::sim::read_plan_csv(kBadPlan, r);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  if (out) *out = r;
  return "no error";
}

std::string plan_at(int line) {
  return kBadPlan.string() + ":" + std::to_string(line) + ": ";
}

std::string plan_with_line(int line, const std::string& replacement) {
  std::vector<std::string> lines = lines_of(good().plan_text);
  lines.at(static_cast<std::size_t>(line - 1)) = replacement;
  return joined(lines);
}

}  // namespace

TEST_CASE("the plan file: every plan at a sample, in order, with steps 1..N of one N") {
  const GoodRun& g = good();
  const std::vector<std::string> lines = lines_of(g.plan_text);
  REQUIRE(lines.size() == 13);
  RunResult back;
  REQUIRE(plan_error(g.plan_text, &back) == "no error");
  REQUIRE(back.plans.size() == 4);
  CHECK(back.plans[3].sample == 40);
  CHECK(back.plans[3].p4 == g.run.plans[3].p4);
  const std::string t10 = cells_of(lines[1])[0];  // "1"

  CHECK_THAT(plan_error(plan_with_line(2, t10 + ",1,nan,0,1")),
             Contains(plan_at(2) + "column p4x: 'nan' is not a finite number"));
  CHECK_THAT(plan_error(plan_with_line(2, t10 + ",1,0,0,1e9")),
             Contains(plan_at(2) + "column p4z: '1e9' is outside the plausible range"));
  CHECK_THAT(plan_error(plan_with_line(2, t10 + ",0,0,0,1")),
             Contains(plan_at(2) + "column step: '0' is not an integer in [1, 1000]"));
  CHECK_THAT(plan_error(plan_with_line(3, t10 + ",3,0,0,1")),
             Contains(plan_at(3) + "column step: '3' where step 2 of the plan at t = 1 s comes"));
  CHECK_THAT(plan_error(plan_with_line(2, "1.05,1,0,0,1")),
             Contains(plan_at(2) + "column t: '1.05' is not a sample of the run"));
  CHECK_THAT(plan_error(plan_with_line(2, "nan,1,0,0,1")),
             Contains(plan_at(2) + "column t: 'nan' is not a finite number"));
  CHECK_THAT(plan_error(plan_with_line(2, "1e9,1,0,0,1")),
             Contains(plan_at(2) + "column t: '1e9' is outside"));
  CHECK_THAT(plan_error(plan_with_line(1, "t,step,p4x,p4y")),
             Contains(plan_at(1) + "no column 'p4z'"));
  CHECK_THAT(plan_error(plan_with_line(1, "t,step,p4x,p4y,p4z,extra")),
             Contains(plan_at(1) + "the header must be 't,step,p4x,p4y,p4z'"));
  // The plan of sample 40 moved before that of sample 12.
  std::vector<std::string> swapped = lines;
  std::rotate(swapped.begin() + 7, swapped.begin() + 10, swapped.end());
  CHECK_THAT(plan_error(joined(swapped)),
             Contains(plan_at(11) + "column t: '" + cells_of(lines[7])[0] + "' goes back in time"));
  // Cut in the last plan, or a step removed from one in the middle.
  CHECK_THAT(plan_error(joined({lines.begin(), lines.end() - 1})),
             Contains(kBadPlan.string() + ": the plan at t = 4 s has 2 steps, the first plan 3"));
  std::vector<std::string> short_plan = lines;
  short_plan.erase(short_plan.begin() + 6);
  CHECK_THAT(plan_error(joined(short_plan)), Contains("the plan at t = 1.1 s has 2 steps"));
  CHECK_THAT(plan_error(g.plan_text.substr(0, g.plan_text.size() - 1)),
             Contains(plan_at(13) + "the last line has no line end"));
  CHECK_THAT(plan_error(""), Contains(kBadPlan.string() + ": empty file"));
  // Cut exactly where a plan ends, or a plan removed: a solve the run used has no plan.
  CHECK_THAT(plan_error(joined({lines.begin(), lines.end() - 3})),
             Contains(kBadPlan.string() + ": no plan at t = 4 s, where the run used a solve"));
  CHECK_THAT(plan_error("t,step,p4x,p4y,p4z\n"), Contains("no plan at t = 1 s"));
}

TEST_CASE("columns of a trajectory file: finite, in range, inf only where allowed") {
  const auto file = work_dir() / "dense.csv";
  const std::vector<rmpc::sim::CsvColumn> columns = {{"t", rmpc::config::limits::kDuration},
                                                     {"clearance", rmpc::sim::kClearance, true}};
  const auto error = [&](const std::string& text) -> std::string {
    write(file, text);
    try {
      rmpc::sim::read_csv_columns(file, columns, "a test");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  };
  write(file, "t,q0,clearance\n0,1,0.5\n0.1,2,inf\n");
  const auto values = rmpc::sim::read_csv_columns(file, columns, "a test");
  REQUIRE(values.size() == 2);
  CHECK(values[0] == std::vector<double>{0.0, 0.1});
  CHECK(std::isinf(values[1][1]));
  const std::string at2 = file.string() + ":2: ";
  CHECK_THAT(error("t,q0,clearance\nnan,1,0.5\n"),
             Contains(at2 + "column t: 'nan' is not a finite"));
  CHECK_THAT(error("t,q0,clearance\ninf,1,0.5\n"),
             Contains(at2 + "column t: 'inf' is not a finite"));
  CHECK_THAT(error("t,q0,clearance\n-1,1,0.5\n"), Contains(at2 + "column t: '-1' is outside"));
  CHECK_THAT(error("t,q0,clearance\n0,nan,0.5\n"),
             Contains(at2 + "column q0: 'nan' is not a finite"));
  CHECK_THAT(error("t,q0,clearance\n0,inf,0.5\n"), Contains(at2 + "column q0: 'inf'"));
  CHECK_THAT(error("t,t,clearance\n0,1,0.5\n"),
             Contains(file.string() + ":1: column 't' appears twice in the header"));
  CHECK_THAT(error("t,,clearance\n0,1,0.5\n"), Contains(":1: column 2 has no name"));
  CHECK_THAT(error("t,q0,clearance\n0,1,0.5"), Contains(at2 + "the last line has no line end"));
  CHECK_THAT(error("t,q0\n0,1\n"), Contains(":1: no column 'clearance' (a test)"));
}

TEST_CASE("a run that does not match its scenario is refused naming the run file") {
  const auto paper = rmpc::sim::load_scenario(kSource / "examples" / "scenarios" / "paper.toml");
  const RunResult back = rmpc::sim::read_run_csv(good().file);
  CHECK_THROWS_WITH(rmpc::sim::check_run_matches(paper, back),
                    Contains(good().file.string() + ": a run of scenario 'short', not of 'paper'"));
  // Names are written with ';' and control characters replaced, and matched so.
  RunResult odd = back;
  odd.scenario = "a;b\tc";
  auto odd_scenario = good().sc;
  odd_scenario.name = "a;b\tc";
  const auto odd_file = work_dir() / "odd.csv";
  rmpc::sim::write_run_csv(odd_file, odd);
  const RunResult odd_back = rmpc::sim::read_run_csv(odd_file);
  CHECK(odd_back.scenario == "a_b_c");
  CHECK_NOTHROW(rmpc::sim::check_run_matches(odd_scenario, odd_back));
  CHECK_NOTHROW(rmpc::sim::check_run_matches(odd_scenario, odd));
  RunResult made_here = good().run;  // no file: the message is the mismatch alone
  CHECK_THROWS_WITH(rmpc::sim::check_run_matches(paper, made_here),
                    Catch::Matchers::StartsWith("a run of scenario 'short'"));
  CHECK_NOTHROW(rmpc::sim::check_run_matches(good().sc, back));
}

TEST_CASE("one-byte mutations of a run and its plans are read or refused, never crash") {
  const GoodRun& g = good();
  std::mt19937 random(13);
  const std::string bytes = std::string("019-.e,;\n\r x+ni") + '\0';
  const auto mutated = [&](std::string text) {
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(random);
    const char c = bytes[std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(random)];
    switch (std::uniform_int_distribution<int>(0, 2)(random)) {
      case 0:
        text[at] = c;
        break;
      case 1:
        text.insert(at, 1, c);
        break;
      default:
        text.erase(at, 1);
    }
    return text;
  };
  int refused = 0;
  for (int i = 0; i < 400; ++i) {
    write(kBad, mutated(g.text));
    try {
      const RunResult r = rmpc::sim::read_run_csv(kBad);
      for (const rmpc::sim::Sample& s : r.samples)
        REQUIRE((std::isfinite(s.t) && s.x.allFinite() && s.u.allFinite() && s.p4.allFinite()));
    } catch (const std::runtime_error& e) {
      REQUIRE_THAT(e.what(), Catch::Matchers::StartsWith(kBad.string() + ":"));
      ++refused;
    }
  }
  CHECK(refused > 150);  // most: a digit changed in a number still makes a valid file
  RunResult r = rmpc::sim::read_run_csv(g.file);
  for (int i = 0; i < 400; ++i) {
    write(kBadPlan, mutated(g.plan_text));
    try {
      rmpc::sim::read_plan_csv(kBadPlan, r);
    } catch (const std::runtime_error& e) {
      REQUIRE_THAT(e.what(), Catch::Matchers::StartsWith(kBadPlan.string() + ":"));
    }
  }
}
