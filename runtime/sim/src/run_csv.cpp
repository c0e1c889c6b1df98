#include "rmpc/sim/run_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "csv_line_reader.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/sim/run_cell_ranges.h"
#include "written_file.h"

namespace rmpc::sim {
namespace {

namespace limits = config::limits;

constexpr std::string_view kMetaPrefix = "# rmpc run: ";
constexpr std::size_t kFixedColumns = 17;  // t .. clearance
constexpr std::size_t kObjectColumns = 4;
constexpr std::array<std::string_view, 2> kControllers = {"rmpc", "ssm"};
// The first line's keys, in the order they are written; all but seed, unavoidable, the
// prediction counts (absent in a file written before they were recorded) and unfinished (written
// only for a run not done) are required.
constexpr std::array<std::string_view, 17> kMetaKeys = {"controller",
                                                        "scenario",
                                                        "arm",
                                                        "arm_fingerprint",
                                                        "dt",
                                                        "link_radius",
                                                        "seed",
                                                        "samples",
                                                        "done",
                                                        "cycles",
                                                        "min_clearance",
                                                        "collisions",
                                                        "struck_while_stopped",
                                                        "unavoidable",
                                                        "prediction_misses",
                                                        "predictions_checked",
                                                        "unfinished"};
constexpr std::int64_t kMaxCount = std::numeric_limits<int>::max();
constexpr std::int64_t kMaxPredictions = std::numeric_limits<long>::max();

std::string_view name_in(const CsvLineReader& in, std::string_view key, std::string_view value) {
  if (value.empty()) in.fail(fmt::format("key {}: empty", key));
  if (run_csv_name(value) != value)
    in.fail(fmt::format("key {}: {} holds a control character", key, quoted(value)));
  return value;
}

std::string_view fingerprint_in(const CsvLineReader& in, std::string_view value) {
  const bool hex = value.size() == 16 && std::all_of(value.begin(), value.end(), [](char c) {
                     return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
                   });
  if (!hex)
    in.fail(fmt::format("key arm_fingerprint: {} is not 16 hexadecimal digits", quoted(value)));
  return value;
}

std::string_view controller_in(const CsvLineReader& in, std::string_view value) {
  if (std::find(kControllers.begin(), kControllers.end(), value) == kControllers.end())
    in.fail(
        fmt::format("key controller: {} is not a controller of rmpc (rmpc or ssm)", quoted(value)));
  return value;
}

int count_in(const CsvLineReader& in, std::string_view label, std::string_view value,
             std::int64_t most = kMaxCount) {
  return static_cast<int>(in.integer_in(value, label, 0, most));
}

// One key of the first line into `r` (samples: the number of rows to come).
void read_meta_value(const CsvLineReader& in, std::string_view key, std::string_view value,
                     RunResult& r, std::size_t& samples) {
  const std::string label = fmt::format("key {}", key);
  RunSummary& s = r.summary;
  if (key == "controller")
    r.controller = controller_in(in, value);
  else if (key == "scenario")
    r.scenario = name_in(in, key, value);
  else if (key == "arm")
    r.arm = name_in(in, key, value);
  else if (key == "arm_fingerprint")
    r.arm_fingerprint = fingerprint_in(in, value);
  else if (key == "dt")
    r.dt = in.number_in(value, label, limits::kSampleTime);
  else if (key == "link_radius")
    r.link_radius = in.number_in(value, label, limits::kLength);
  else if (key == "seed")
    r.seed = in.unsigned_integer(value, label);
  else if (key == "samples")
    samples = static_cast<std::size_t>(in.integer_in(value, label, 1, kMaxRunSamples));
  else if (key == "done")
    s.task_done = in.flag(value, label);
  else if (key == "cycles")
    s.cycles_done = count_in(in, label, value, limits::kMaxCycles);
  else if (key == "min_clearance")
    s.min_clearance = in.number_in(value, label, kClearance, true);
  else if (key == "collisions")
    s.collisions = count_in(in, label, value);
  else if (key == "struck_while_stopped")
    s.struck_while_stopped = count_in(in, label, value);
  else if (key == "unavoidable")
    s.unavoidable_contacts = count_in(in, label, value);
  else if (key == "prediction_misses")
    s.prediction_misses = in.integer_in(value, label, 0, kMaxPredictions);
  else if (key == "predictions_checked")
    s.predictions_checked = in.integer_in(value, label, 0, kMaxPredictions);
  else if (key == "unfinished")
    s.unfinished = name_in(in, key, value);
}

// The first line into `r`; returns the number of samples it announces.
std::size_t read_meta(CsvLineReader& in, RunResult& r) {
  if (!in.next()) in.fail_file("empty file, not a run of rmpc simulate");
  if (in.line().rfind(kMetaPrefix, 0) != 0)
    in.fail(fmt::format("the first line must start with '{}' (a run written by rmpc simulate)",
                        kMetaPrefix));
  std::vector<std::string_view> seen;
  std::size_t samples = 0;
  // Room for a few unknown or repeated keys, each then named; a line of far more is refused.
  constexpr std::size_t kMaxFields = 4 * kMetaKeys.size();
  for (std::string_view field :
       in.fields(std::string_view(in.line()).substr(kMetaPrefix.size()), ';', kMaxFields)) {
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    const std::size_t eq = field.find('=');
    if (eq == std::string_view::npos) in.fail(fmt::format("{} is not key=value", quoted(field)));
    const std::string_view key = field.substr(0, eq), value = field.substr(eq + 1);
    if (std::find(kMetaKeys.begin(), kMetaKeys.end(), key) == kMetaKeys.end())
      in.fail(fmt::format("unknown key {} in the first line", quoted(key)));
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      in.fail(fmt::format("key {} appears twice in the first line", key));
    seen.push_back(key);
    read_meta_value(in, key, value, r, samples);
  }
  for (std::string_view key : kMetaKeys) {
    if (key == "seed" || key == "unavoidable" || key == "prediction_misses" ||
        key == "predictions_checked" || key == "unfinished" ||
        std::find(seen.begin(), seen.end(), key) != seen.end())
      continue;
    if (key == "samples")
      in.fail(
          "the first line has no samples= (a run written by an older rmpc, whose truncation "
          "cannot be detected): make the run again with rmpc simulate or rmpc compare");
    in.fail(fmt::format("the first line has no {}", key));
  }
  return samples;
}

// The header line; returns its columns (the number of objects follows from them).
std::vector<std::string> read_header(CsvLineReader& in) {
  if (!in.next()) in.fail_file("truncated: no header line");
  const std::vector<std::string_view> header = in.fields(in.line(), ',', kMaxCsvColumns);
  if (header.size() < kFixedColumns || (header.size() - kFixedColumns) % kObjectColumns != 0 ||
      (header.size() - kFixedColumns) / kObjectColumns > limits::kMaxObjects)
    in.fail(fmt::format("the header has {} columns, expected 17 + 4 per object (at most {})",
                        header.size(), limits::kMaxObjects));
  const std::string expected_header =
      run_csv_header((header.size() - kFixedColumns) / kObjectColumns);
  std::vector<std::string> columns;
  for (std::string_view c : split(expected_header, ',')) columns.emplace_back(c);
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (header[c] != columns[c])
      in.fail(fmt::format("column {} is {}, expected '{}'", c + 1, quoted(header[c]), columns[c]));
  return columns;
}

// The time of sample k, which must be k dt (as the simulator makes it).
double time_in(const CsvLineReader& in, std::string_view text, std::size_t k, const RunResult& r) {
  const double t = in.number_in(text, "column t", limits::kDuration);
  const double expected = static_cast<double>(k) * r.dt;
  if (std::abs(t - expected) <= 1e-6 * r.dt) return t;
  if (k > 0 && t == r.samples[k - 1].t)
    in.fail(fmt::format("column t: {} repeats the time of the row before (a duplicated row?)",
                        quoted(text)));
  if (k > 0 && t < r.samples[k - 1].t)
    in.fail(fmt::format("column t: {} goes back in time (rows out of order?)", quoted(text)));
  in.fail(fmt::format(
      "column t: {} is not the time of sample {}, {} s: the samples go by the sample time {} s "
      "from 0 (a row missing or added?)",
      quoted(text), k, expected, r.dt));
}

// Row k (line() of `in`) into r.samples and r.objects.
void read_row(const CsvLineReader& in, const std::vector<std::string>& columns, std::size_t k,
              RunResult& r) {
  const std::vector<std::string_view> f = in.cells(columns.size());
  const auto num = [&](std::size_t c, const config::PlausibleRange& range, bool inf = false) {
    return in.number_in(f[c], "column " + columns[c], range, inf);
  };
  Sample& s = r.samples.emplace_back();
  s.t = time_in(in, f[0], k, r);
  for (int j = 0; j < 4; ++j) {
    s.x[j] = num(1 + static_cast<std::size_t>(j), limits::kAngle);
    s.u[j] = num(5 + static_cast<std::size_t>(j), limits::kRate);
  }
  const std::optional<control::Mode> mode = control::mode_from_name(f[9]);
  if (!mode)
    in.fail(fmt::format("column mode: unknown mode {} (nominal, rmpc, rejoin, slowed or stopped)",
                        quoted(f[9])));
  s.mode = *mode;
  s.fallback = in.flag(f[10], "column fallback");
  s.solve_ms = num(11, kSolveMs);
  s.iterations = static_cast<int>(in.integer_in(f[12], "column iterations", 0, kMaxCount));
  s.solved = s.iterations > 0;
  s.p4 = Eigen::Vector3d(num(13, limits::kCoordinate), num(14, limits::kCoordinate),
                         num(15, limits::kCoordinate));
  s.clearance = num(16, kClearance, true);
  for (std::size_t i = 0; i < r.object_count; ++i) {
    const std::size_t c = kFixedColumns + kObjectColumns * i;
    r.objects.push_back(
        ObjectState{Eigen::Vector2d(num(c, kObjectCoordinate), num(c + 1, kObjectCoordinate)),
                    num(c + 2, limits::kLength), in.flag(f[c + 3], "column " + columns[c + 3])});
  }
}

// The first line's outcome against the rows: the least clearance is the rows' least, and there
// were contacts exactly when it is not positive (the simulator counts one at clearance <= 0).
void check_outcome(const CsvLineReader& in, const RunResult& r) {
  double least = std::numeric_limits<double>::infinity();
  for (const Sample& s : r.samples) least = std::min(least, s.clearance);
  const RunSummary& o = r.summary;
  if (o.min_clearance != least)
    in.fail_file(fmt::format(
        "the first line's min_clearance={} is not the rows' least clearance {}: the file was "
        "changed",
        o.min_clearance, least));
  const int contacts = o.collisions + o.struck_while_stopped + o.unavoidable_contacts;
  if ((contacts > 0) != (least <= 0.0))
    in.fail_file(fmt::format(
        "the first line has {} contacts (collisions + struck_while_stopped + unavoidable) with "
        "min_clearance={}: "
        "a contact is a clearance <= 0, so the file was changed",
        contacts, o.min_clearance));
  if (o.task_done && !o.unfinished.empty())
    in.fail_file(fmt::format("the first line has done=1 and unfinished={}", o.unfinished));
  if (o.prediction_misses > o.predictions_checked)
    in.fail_file(fmt::format("the first line has prediction_misses={} above predictions_checked={}",
                             o.prediction_misses, o.predictions_checked));
}

}  // namespace

std::string run_csv_name(std::string_view name) {
  std::string s(name);
  for (char& c : s)
    if (c == ';' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
  return s;
}

std::string run_csv_header(std::size_t object_count) {
  std::string h =
      "t,alpha,beta,gamma,theta,u_alpha,u_beta,u_gamma,u_theta,mode,fallback,solve_ms,iterations,"
      "p4x,p4y,p4z,clearance";
  for (std::size_t i = 0; i < object_count; ++i)
    h += fmt::format(",obj{0}_x,obj{0}_y,obj{0}_h,obj{0}_present", i);
  return h;
}

void write_run_csv(std::FILE* out, const RunResult& r) {
  fmt::print(out,
             "{}controller={}; scenario={}; arm={}; arm_fingerprint={}; dt={}; link_radius={}{}; "
             "samples={}; done={}; cycles={}; min_clearance={}; collisions={}; "
             "struck_while_stopped={}; unavoidable={}; prediction_misses={}; "
             "predictions_checked={}{}\n",
             kMetaPrefix, run_csv_name(r.controller), run_csv_name(r.scenario), run_csv_name(r.arm),
             r.arm_fingerprint, r.dt, r.link_radius,
             r.seed ? fmt::format("; seed={}", *r.seed) : std::string(), r.samples.size(),
             r.summary.task_done ? 1 : 0, r.summary.cycles_done, r.summary.min_clearance,
             r.summary.collisions, r.summary.struck_while_stopped, r.summary.unavoidable_contacts,
             r.summary.prediction_misses, r.summary.predictions_checked,
             r.summary.task_done || r.summary.unfinished.empty()
                 ? std::string()
                 : fmt::format("; unfinished={}", run_csv_name(r.summary.unfinished)));
  fmt::print(out, "{}\n", run_csv_header(r.object_count));
  fmt::memory_buffer row;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const Sample& s = r.samples[k];
    row.clear();
    auto it = std::back_inserter(row);
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{:d},{},{},{},{},{},{}", s.t, s.x[0], s.x[1],
                   s.x[2], s.x[3], s.u[0], s.u[1], s.u[2], s.u[3], control::mode_name(s.mode),
                   s.fallback ? 1 : 0, s.solve_ms, s.iterations, s.p4.x(), s.p4.y(), s.p4.z(),
                   s.clearance);
    for (std::size_t i = 0; i < r.object_count; ++i) {
      const ObjectState& o = r.object(k, i);
      fmt::format_to(it, ",{},{},{},{:d}", o.position.x(), o.position.y(), o.height,
                     o.present ? 1 : 0);
    }
    row.push_back('\n');
    std::fwrite(row.data(), 1, row.size(), out);
  }
}

void write_run_csv(const std::filesystem::path& path, const RunResult& r) {
  WrittenFile f = open_for_writing(path);
  write_run_csv(f.get(), r);
  close_written(std::move(f), path);
}

RunResult read_run_csv(const std::filesystem::path& path) {
  CsvLineReader in(path);
  RunResult r;
  r.file = path;
  const std::size_t samples = read_meta(in, r);
  const std::vector<std::string> columns = read_header(in);
  r.object_count = (columns.size() - kFixedColumns) / kObjectColumns;
  while (in.next()) {
    if (r.samples.size() == samples)
      in.fail(fmt::format("a row after the {} samples the first line announces", samples));
    read_row(in, columns, r.samples.size(), r);
  }
  if (r.samples.empty()) in.fail_file("truncated: no samples after the header");
  if (r.samples.size() != samples)
    in.fail_file(fmt::format(
        "truncated: {} rows of the {} samples the first line announces (rows removed or cut?)",
        r.samples.size(), samples));
  check_outcome(in, r);
  r.t_final = r.samples.back().t + r.dt;
  r.x_final = model::euler_step(r.samples.back().x, r.samples.back().u, r.dt);
  RunSummary& s = r.summary;
  s.simulated_time = r.t_final;
  s.completion_time = s.task_done ? r.t_final : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace rmpc::sim
