// Mutated scenario files through sim::parse_scenario (their arm files found from --base-dir):
// each is taken or refused with a config::ConfigError whose message starts with the file it is
// about (the scenario, or the arm file it names), and a scenario it takes has every value in its
// range (config::limits); nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_driver.h"
#include "plausibility_check.h"
#include "rmpc/config/config_error.h"
#include "rmpc/sim/scenario.h"

namespace {

using rmpc::fuzz::Verdict;

constexpr const char* kSourceName = "fuzzed-scenario.toml";

rmpc::fuzz::FuzzTarget make_target(const rmpc::fuzz::FuzzDriver& driver) {
  const std::filesystem::path base_dir = driver.extra("--base-dir");
  return {"scenario", 15.0, driver.corpus_mutator(), [base_dir](const std::string& text) {
            try {
              rmpc::fuzz::PlausibilityCheck::scenario(
                  rmpc::sim::parse_scenario(text, kSourceName, base_dir));
              return Verdict::kAccepted;
            } catch (const rmpc::config::ConfigError& e) {
              rmpc::fuzz::require_located(e.what(), e.file());
              return Verdict::kRefused;
            }
          }};
}

}  // namespace

RMPC_FUZZ_ENTRY(make_target, "--base-dir")
