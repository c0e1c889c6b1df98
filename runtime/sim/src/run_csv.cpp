#include "rmpc/sim/run_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "rmpc/config/arm_fingerprint.h"

namespace rmpc::sim {
namespace {

constexpr std::string_view kMetaPrefix = "# rmpc run: ";
constexpr std::size_t kFixedColumns = 17;  // t .. clearance
constexpr std::size_t kObjectColumns = 4;

std::string sanitized(std::string_view name) {
  std::string s(name);
  for (char& c : s)
    if (c == ';' || c == '\n' || c == '\r') c = '_';
  return s;
}

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File open_for_writing(const std::filesystem::path& path) {
  errno = 0;
  File f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f)
    throw std::runtime_error(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  return f;
}

void close_written(File f, const std::filesystem::path& path) {
  const bool failed = std::ferror(f.get()) != 0;
  if (std::fclose(f.release()) != 0 || failed)
    throw std::runtime_error(fmt::format("{}: cannot write the file", path.string()));
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0;;) {
    const std::size_t end = line.find(sep, begin);
    fields.push_back(line.substr(begin, end == std::string_view::npos ? end : end - begin));
    if (end == std::string_view::npos) return fields;
    begin = end + 1;
  }
}

// Reads one file line by line; every error names the file and line.
class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& path) : path_(path), in_(path) {
    if (!in_) fail_file(fmt::format("cannot open: {}", std::strerror(errno)));
  }
  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++number_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    return true;
  }
  const std::string& line() const { return line_; }
  [[noreturn]] void fail(std::string_view what) const {
    throw std::runtime_error(fmt::format("{}:{}: {}", path_.string(), number_, what));
  }
  [[noreturn]] void fail_file(std::string_view what) const {
    throw std::runtime_error(fmt::format("{}: {}", path_.string(), what));
  }
  double number(std::string_view text, std::string_view column) const {
    if (text == "inf") return std::numeric_limits<double>::infinity();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || text.empty())
      fail(fmt::format("column {}: '{}' is not a number", column, text));
    return v;
  }
  std::uint64_t unsigned_number(std::string_view text, std::string_view column) const {
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || text.empty())
      fail(fmt::format("{}: '{}' is not an unsigned integer", column, text));
    return v;
  }
  // The line's comma-separated values, which must be as many as the header's columns.
  std::vector<std::string_view> values(std::size_t columns) const {
    std::vector<std::string_view> f = split(line_, ',');
    if (f.size() != columns)
      fail(fmt::format("{} values, the header has {} columns (truncated?)", f.size(), columns));
    return f;
  }
  bool flag(std::string_view text, std::string_view column) const {
    if (text != "0" && text != "1")
      fail(fmt::format("column {}: '{}' is not 0 or 1", column, text));
    return text == "1";
  }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::string line_;
  int number_ = 0;
};

}  // namespace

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
             "done={}; cycles={}; min_clearance={}; collisions={}; struck_while_stopped={}\n",
             kMetaPrefix, sanitized(r.controller), sanitized(r.scenario), sanitized(r.arm),
             r.arm_fingerprint, r.dt, r.link_radius,
             r.seed ? fmt::format("; seed={}", *r.seed) : std::string(),
             r.summary.task_done ? 1 : 0, r.summary.cycles_done, r.summary.min_clearance,
             r.summary.collisions, r.summary.struck_while_stopped);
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
  File f = open_for_writing(path);
  write_run_csv(f.get(), r);
  close_written(std::move(f), path);
}

void write_plan_csv(const std::filesystem::path& path, const RunResult& r) {
  File f = open_for_writing(path);
  fmt::print(f.get(), "t,step,p4x,p4y,p4z\n");
  for (const PlanRecord& plan : r.plans)
    for (std::size_t j = 0; j < plan.p4.size(); ++j)
      fmt::print(f.get(), "{},{},{},{},{}\n", r.samples.at(plan.sample).t, j + 1, plan.p4[j].x(),
                 plan.p4[j].y(), plan.p4[j].z());
  close_written(std::move(f), path);
}

std::filesystem::path plan_csv_path(const std::filesystem::path& run_csv) {
  std::filesystem::path p = run_csv;
  return p.replace_extension(".plan.csv");
}

RunResult read_run_csv(const std::filesystem::path& path) {
  LineReader in(path);
  RunResult r;
  if (!in.next()) in.fail_file("empty file, not a run of rmpc simulate");
  if (in.line().rfind(kMetaPrefix, 0) != 0)
    in.fail(fmt::format("the first line must start with '{}' (a run written by rmpc simulate)",
                        kMetaPrefix));
  std::vector<std::string_view> missing = {
      "controller",          "scenario", "arm",    "arm_fingerprint", "dt",
      "link_radius",         "done",     "cycles", "min_clearance",   "collisions",
      "struck_while_stopped"};
  for (std::string_view field :
       split(std::string_view(in.line()).substr(kMetaPrefix.size()), ';')) {
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    const std::size_t eq = field.find('=');
    if (eq == std::string_view::npos) in.fail(fmt::format("'{}' is not key=value", field));
    const std::string_view key = field.substr(0, eq), value = field.substr(eq + 1);
    std::erase(missing, key);
    if (key == "controller")
      r.controller = value;
    else if (key == "scenario")
      r.scenario = value;
    else if (key == "arm")
      r.arm = value;
    else if (key == "arm_fingerprint")
      r.arm_fingerprint = value;
    else if (key == "dt")
      r.dt = in.number(value, key);
    else if (key == "link_radius")
      r.link_radius = in.number(value, key);
    else if (key == "seed")
      r.seed = in.unsigned_number(value, key);
    else if (key == "done")
      r.summary.task_done = in.unsigned_number(value, key) != 0;
    else if (key == "cycles")
      r.summary.cycles_done = static_cast<int>(in.unsigned_number(value, key));
    else if (key == "min_clearance")
      r.summary.min_clearance = in.number(value, key);
    else if (key == "collisions")
      r.summary.collisions = static_cast<int>(in.unsigned_number(value, key));
    else if (key == "struck_while_stopped")
      r.summary.struck_while_stopped = static_cast<int>(in.unsigned_number(value, key));
  }
  if (!missing.empty()) in.fail(fmt::format("the first line has no {}", missing.front()));

  if (!in.next()) in.fail_file("truncated: no header line");
  const std::vector<std::string_view> header = split(in.line(), ',');
  if (header.size() < kFixedColumns || (header.size() - kFixedColumns) % kObjectColumns != 0)
    in.fail(fmt::format("the header has {} columns, expected 17 + 4 per object", header.size()));
  r.object_count = (header.size() - kFixedColumns) / kObjectColumns;
  const std::string expected_header = run_csv_header(r.object_count);
  const std::vector<std::string_view> expected = split(expected_header, ',');
  for (std::size_t c = 0; c < expected.size(); ++c)
    if (header[c] != expected[c])
      in.fail(fmt::format("column {} is '{}', expected '{}'", c + 1, header[c], expected[c]));

  while (in.next()) {
    if (in.line().empty()) continue;
    const std::vector<std::string_view> f = in.values(header.size());
    const auto num = [&](std::size_t c) { return in.number(f[c], header[c]); };
    Sample& s = r.samples.emplace_back();
    s.t = num(0);
    for (int j = 0; j < 4; ++j) {
      s.x[j] = num(1 + static_cast<std::size_t>(j));
      s.u[j] = num(5 + static_cast<std::size_t>(j));
    }
    const std::optional<control::Mode> mode = control::mode_from_name(f[9]);
    if (!mode) in.fail(fmt::format("column mode: unknown mode '{}'", f[9]));
    s.mode = *mode;
    s.fallback = in.flag(f[10], header[10]);
    s.solve_ms = num(11);
    s.iterations = static_cast<int>(num(12));
    s.solved = s.iterations > 0;
    s.p4 = Eigen::Vector3d(num(13), num(14), num(15));
    s.clearance = num(16);
    for (std::size_t i = 0; i < r.object_count; ++i) {
      const std::size_t c = kFixedColumns + kObjectColumns * i;
      r.objects.push_back(ObjectState{Eigen::Vector2d(num(c), num(c + 1)), num(c + 2),
                                      in.flag(f[c + 3], header[c + 3])});
    }
  }
  if (r.samples.empty()) in.fail_file("truncated: no samples after the header");
  r.t_final = r.samples.back().t + r.dt;
  r.x_final = model::euler_step(r.samples.back().x, r.samples.back().u, r.dt);
  RunSummary& s = r.summary;
  s.simulated_time = r.t_final;
  s.completion_time = s.task_done ? r.t_final : std::numeric_limits<double>::quiet_NaN();
  return r;
}

void read_plan_csv(const std::filesystem::path& path, RunResult& r) {
  LineReader in(path);
  if (!in.next()) in.fail_file("empty file, not the plans of rmpc simulate");
  const std::vector<std::string> header = [&] {
    std::vector<std::string> h;
    for (std::string_view c : split(in.line(), ',')) h.emplace_back(c);
    return h;
  }();
  const auto column = [&](std::string_view name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) in.fail(fmt::format("no column '{}'", name));
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t ct = column("t"), cx = column("p4x"), cy = column("p4y"), cz = column("p4z");
  r.plans.clear();
  while (in.next()) {
    if (in.line().empty()) continue;
    const std::vector<std::string_view> f = in.values(header.size());
    const double t = in.number(f[ct], "t");
    const double k = std::round(t / r.dt);
    if (!(k >= 0.0 && k < static_cast<double>(r.samples.size())) ||
        std::abs(r.samples[static_cast<std::size_t>(k)].t - t) > 1e-6 * r.dt)
      in.fail(fmt::format("t = {} is not a sample of the run", f[ct]));
    const auto sample = static_cast<std::size_t>(k);
    if (r.plans.empty() || r.plans.back().sample != sample) {
      if (!r.plans.empty() && r.plans.back().sample > sample)
        in.fail(fmt::format("t = {} goes back in time", f[ct]));
      r.plans.push_back(PlanRecord{sample, {}});
    }
    r.plans.back().p4.emplace_back(in.number(f[cx], "p4x"), in.number(f[cy], "p4y"),
                                   in.number(f[cz], "p4z"));
  }
}

std::vector<std::vector<double>> read_csv_columns(const std::filesystem::path& path,
                                                  const std::vector<std::string>& names,
                                                  std::string_view what) {
  LineReader in(path);
  if (!in.next()) in.fail_file(fmt::format("empty file (expected: {})", what));
  const std::vector<std::string> header = [&] {
    std::vector<std::string> h;
    for (std::string_view c : split(in.line(), ',')) h.emplace_back(c);
    return h;
  }();
  std::vector<std::size_t> at;
  for (const std::string& name : names) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) in.fail(fmt::format("no column '{}' ({})", name, what));
    at.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<std::vector<double>> columns(names.size());
  while (in.next()) {
    if (in.line().empty()) continue;
    const std::vector<std::string_view> f = in.values(header.size());
    for (std::size_t c = 0; c < names.size(); ++c)
      columns[c].push_back(in.number(f[at[c]], names[c]));
  }
  return columns;
}

Scenario scenario_of_run(const Scenario& scenario, const RunResult& run) {
  if (!run.seed || scenario.random.count == 0 || *run.seed == scenario.random.seed) return scenario;
  return reseeded(scenario, *run.seed);
}

void check_run_matches(const Scenario& sc, const RunResult& run) {
  if (run.scenario != sc.name)
    throw std::invalid_argument(
        fmt::format("a run of scenario '{}', not of '{}'", run.scenario, sc.name));
  const std::string fp = config::arm_fingerprint(sc.arm);
  if (run.arm_fingerprint != fp)
    throw std::invalid_argument(
        fmt::format("a run of arm '{}' (arm_fingerprint {}), but the scenario's arm is '{}' "
                    "(arm_fingerprint {}): simulate it again with this scenario",
                    run.arm, run.arm_fingerprint, sc.arm.name, fp));
  // Both are written in the shortest form that reads back exactly.
  if (run.dt != sc.arm.dt)
    throw std::invalid_argument(
        fmt::format("the run's sample time {} s is not the arm's {} s", run.dt, sc.arm.dt));
  if (run.link_radius != sc.link_radius)
    throw std::invalid_argument(fmt::format("the run's link radius {} m is not the scenario's {} m",
                                            run.link_radius, sc.link_radius));
  if (run.object_count != sc.objects.size())
    throw std::invalid_argument(fmt::format("the run has {} objects, the scenario '{}' has {}",
                                            run.object_count, sc.name, sc.objects.size()));
  if (run.seed && sc.random.count > 0 && *run.seed != sc.random.seed)
    throw std::invalid_argument(
        fmt::format("the run's objects were drawn with seed {}, the scenario's with seed {}",
                    *run.seed, sc.random.seed));
  if (run.samples.empty()) throw std::invalid_argument("the run has no samples");
}

}  // namespace rmpc::sim
