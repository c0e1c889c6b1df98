// A run read with the scenario it was made with: the objects of its seed, and what must agree.
#include <fmt/format.h>

#include <stdexcept>
#include <string>

#include "rmpc/config/arm_fingerprint.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_matches.h"

namespace rmpc::sim {
namespace {

// The message names the run's file where it was read from one, as every reader's errors do.
[[noreturn]] void mismatch(const RunResult& run, const std::string& what) {
  throw std::invalid_argument(run.file.empty() ? what
                                               : fmt::format("{}: {}", run.file.string(), what));
}

}  // namespace

Scenario scenario_of_run(const Scenario& scenario, const RunResult& run) {
  if (!run.seed || scenario.random.count == 0 || *run.seed == scenario.random.seed) return scenario;
  return reseeded(scenario, *run.seed);
}

void check_run_matches(const Scenario& sc, const RunResult& run) {
  if (run_csv_name(run.scenario) != run_csv_name(sc.name))  // as a run's file holds them
    mismatch(run, fmt::format("a run of scenario '{}', not of '{}'", run.scenario, sc.name));
  const std::string fp = config::arm_fingerprint(sc.arm);
  if (run.arm_fingerprint != fp)
    mismatch(run, fmt::format("a run of arm '{}' (arm_fingerprint {}), but the scenario's arm is "
                              "'{}' (arm_fingerprint {}): simulate it again with this scenario",
                              run.arm, run.arm_fingerprint, sc.arm.name, fp));
  // Both are written in the shortest form that reads back exactly.
  if (run.dt != sc.arm.dt)
    mismatch(run,
             fmt::format("the run's sample time {} s is not the arm's {} s", run.dt, sc.arm.dt));
  if (run.link_radius != sc.link_radius)
    mismatch(run, fmt::format("the run's link radius {} m is not the scenario's {} m",
                              run.link_radius, sc.link_radius));
  if (run.object_count != sc.objects.size())
    mismatch(run, fmt::format("the run has {} objects, the scenario '{}' has {}", run.object_count,
                              sc.name, sc.objects.size()));
  if (run.seed && sc.random.count > 0 && *run.seed != sc.random.seed)
    mismatch(run,
             fmt::format("the run's objects were drawn with seed {}, the scenario's with seed {}",
                         *run.seed, sc.random.seed));
  if (run.samples.empty()) mismatch(run, "the run has no samples");
}

}  // namespace rmpc::sim
