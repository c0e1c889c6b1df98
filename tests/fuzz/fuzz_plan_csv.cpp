// Mutated plan files (written by rmpc simulate beside its run) through sim::read_plan_csv, for
// the run given as --run, each written to a temporary file: each is refused with a
// std::runtime_error whose message starts with the file's path, or taken with finite plans.
// Nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "fuzz_driver.h"
#include "rmpc/sim/plan_csv.h"
#include "rmpc/sim/run_csv.h"
#include "scratch_directory.h"

namespace {

using rmpc::fuzz::Verdict;

rmpc::fuzz::FuzzTarget make_target(const rmpc::fuzz::FuzzDriver& driver) {
  auto run =
      std::make_shared<const rmpc::sim::RunResult>(rmpc::sim::read_run_csv(driver.extra("--run")));
  auto scratch = std::make_shared<rmpc::fuzz::ScratchDirectory>("plan_csv");
  return {"plan_csv", 15.0, driver.corpus_mutator(), [run, scratch](const std::string& text) {
            const std::filesystem::path file = scratch->path() / "fuzzed.plan.csv";
            rmpc::fuzz::write_bytes(file, text);
            rmpc::sim::RunResult r = *run;
            try {
              rmpc::sim::read_plan_csv(file, r);
            } catch (const std::runtime_error& e) {
              rmpc::fuzz::require_located(e.what(), file.string());
              return Verdict::kRefused;
            }
            for (const rmpc::sim::PlanRecord& plan : r.plans)
              for (const auto& p : plan.p4)
                if (!p.allFinite())
                  throw rmpc::fuzz::FuzzFailure("accepted a plan point that is not finite");
            return Verdict::kAccepted;
          }};
}

}  // namespace

RMPC_FUZZ_ENTRY(make_target, "--run")
