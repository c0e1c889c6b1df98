// Mutated fault-event files (written by rmpc simulate beside its run) through
// sim::read_events_csv, for the run given as --run, each written to a temporary file: each is
// refused with a std::runtime_error whose message starts with the file's path, or taken with
// every event at a sample of the run, of one of its objects (or -1) and with a cause it may carry.
// Nothing else may escape.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "fuzz_driver.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_events_csv.h"
#include "scratch_directory.h"

namespace {

using rmpc::fuzz::Verdict;

void check_event(const rmpc::sim::RunResult& r, const rmpc::sim::RunEvent& e) {
  const bool at_sample = std::any_of(r.samples.begin(), r.samples.end(),
                                     [&](const rmpc::sim::Sample& s) { return s.t == e.t; });
  if (!at_sample) throw rmpc::fuzz::FuzzFailure("accepted an event at no sample of the run");
  if (e.object < -1 || e.object >= static_cast<int>(r.object_count))
    throw rmpc::fuzz::FuzzFailure("accepted an event of an object the run does not have");
  const auto causes = rmpc::sim::run_event_causes(e.kind);
  if (causes.empty() != e.cause.empty() ||
      (!causes.empty() && std::find(causes.begin(), causes.end(), e.cause) == causes.end()))
    throw rmpc::fuzz::FuzzFailure("accepted a cause the event cannot carry");
}

rmpc::fuzz::FuzzTarget make_target(const rmpc::fuzz::FuzzDriver& driver) {
  auto run =
      std::make_shared<const rmpc::sim::RunResult>(rmpc::sim::read_run_csv(driver.extra("--run")));
  auto scratch = std::make_shared<rmpc::fuzz::ScratchDirectory>("events_csv");
  return {"events_csv", 15.0, driver.corpus_mutator(), [run, scratch](const std::string& text) {
            const std::filesystem::path file = scratch->path() / "fuzzed.events.csv";
            rmpc::fuzz::write_bytes(file, text);
            rmpc::sim::RunResult r = *run;
            try {
              rmpc::sim::read_events_csv(file, r);
            } catch (const std::runtime_error& e) {
              rmpc::fuzz::require_located(e.what(), file.string());
              return Verdict::kRefused;
            }
            for (const rmpc::sim::RunEvent& e : r.events) check_event(r, e);
            return Verdict::kAccepted;
          }};
}

}  // namespace

RMPC_FUZZ_ENTRY(make_target, "--run")
