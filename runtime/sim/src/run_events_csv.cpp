#include "rmpc/sim/run_events_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "csv_line_reader.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/sim/summary_statistics.h"

namespace rmpc::sim {
namespace {

constexpr std::string_view kHeader = "t,object,event,cause";
constexpr std::string_view kNoCause = "-";

// The sample of the run whose time `text` is.
std::size_t sample_at(const CsvLineReader& in, std::string_view text, const RunResult& r) {
  const double t = in.number_in(text, "column t", config::limits::kDuration);
  const double k = std::round(t / r.dt);
  if (!(k >= 0.0 && k < static_cast<double>(r.samples.size())) ||
      std::abs(r.samples[static_cast<std::size_t>(k)].t - t) > 1e-6 * r.dt)
    in.fail(fmt::format("column t: {} is not a sample of the run", quoted(text)));
  return static_cast<std::size_t>(k);
}

std::string_view cause_in(const CsvLineReader& in, std::string_view text, RunEventKind kind) {
  const auto causes = run_event_causes(kind);
  if (causes.empty()) {
    if (text != kNoCause)
      in.fail(fmt::format("column cause: {} where a {} event has none ('-')", quoted(text),
                          run_event_name(kind)));
    return {};
  }
  for (std::string_view c : causes)
    if (c == text) return c;  // the static name, not the line's text
  std::string list;
  for (std::string_view c : causes) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", c);
  in.fail(fmt::format("column cause: {} is not a cause of a {} event ({})", quoted(text),
                      run_event_name(kind), list));
}

// A blocked event (the last of `events`) names an object and comes while no blockage is in force
// (`open`: its index, or none); an unblocked one lifts the blockage in force, naming its object
// and station.
constexpr std::size_t kNone = static_cast<std::size_t>(-1);
void check_blockage(const CsvLineReader& in, const std::vector<RunEvent>& events,
                    std::size_t& open) {
  const RunEvent& e = events.back();
  if (e.kind == RunEventKind::kBlocked) {
    if (e.object < 0) in.fail("column object: a blocked event must name an object, not -1");
    if (open != kNone)
      in.fail(
          fmt::format("a blocked event while object {} still blocks the {} (no unblocked event)",
                      events[open].object, events[open].cause));
    open = events.size() - 1;
  } else if (e.kind == RunEventKind::kUnblocked) {
    if (open == kNone || events[open].object != e.object || events[open].cause != e.cause)
      in.fail(fmt::format("an unblocked event of object {} at the {} without its blocked event",
                          e.object, e.cause));
    open = kNone;
  }
}

}  // namespace

std::filesystem::path events_csv_path(const std::filesystem::path& run_csv) {
  std::filesystem::path p = run_csv;
  return p.replace_extension(".events.csv");
}

void write_events_csv(const std::filesystem::path& path, const RunResult& r) {
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f)
    throw std::runtime_error(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  fmt::print(f.get(), "{}\n", kHeader);
  for (const RunEvent& e : r.events)
    fmt::print(f.get(), "{},{},{},{}\n", e.t, e.object, run_event_name(e.kind),
               e.cause.empty() ? kNoCause : e.cause);
  const bool failed = std::ferror(f.get()) != 0;
  if (std::fclose(f.release()) != 0 || failed)
    throw std::runtime_error(fmt::format("{}: cannot write the file", path.string()));
}

void read_events_csv(const std::filesystem::path& path, RunResult& r) {
  CsvLineReader in(path);
  if (!in.next()) in.fail_file("empty file, not the events of rmpc simulate");
  if (in.line() != kHeader) in.fail(fmt::format("the header must be '{}'", kHeader));
  r.events.clear();
  std::size_t last = 0;
  const auto most_object = static_cast<std::int64_t>(r.object_count) - 1;
  std::size_t open = kNone;  // the blockage in force
  while (in.next()) {
    const std::vector<std::string_view> f = in.cells(4);
    const std::size_t sample = sample_at(in, f[0], r);
    if (sample < last) in.fail(fmt::format("column t: {} goes back in time", quoted(f[0])));
    last = sample;
    const auto object = static_cast<int>(in.integer_in(f[1], "column object", -1, most_object));
    const std::optional<RunEventKind> kind = run_event_from_name(f[2]);
    if (!kind)
      in.fail(fmt::format(
          "column event: unknown event {} (dropout, missed, invalid, outlier, frozen, late, "
          "rejected, predicted, stop, fallback, intervention, blocked or unblocked)",
          quoted(f[2])));
    r.events.push_back(RunEvent{r.samples[sample].t, object, *kind, cause_in(in, f[3], *kind)});
    check_blockage(in, r.events, open);
  }
  count_events(r.events, r.summary);
  fill_outcome(r);
}

}  // namespace rmpc::sim
