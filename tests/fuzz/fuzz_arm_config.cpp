// Mutated arm files through config::parse_arm_config: each is taken or refused with a
// config::ConfigError whose message starts with the file's name, and an arm it takes has every
// value in its range (config::limits); nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_driver.h"
#include "plausibility_check.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/config/config_error.h"

namespace {

using rmpc::fuzz::Verdict;

constexpr const char* kSourceName = "fuzzed-arm.toml";

rmpc::fuzz::FuzzTarget make_target(const rmpc::fuzz::FuzzDriver& driver) {
  return {"arm_config", 15.0, driver.corpus_mutator(), [](const std::string& text) {
            try {
              rmpc::fuzz::PlausibilityCheck::arm(rmpc::config::parse_arm_config(text, kSourceName));
              return Verdict::kAccepted;
            } catch (const rmpc::config::ConfigError& e) {
              if (e.file() != kSourceName)
                throw rmpc::fuzz::FuzzFailure("the error names '" + e.file() + "': " + e.what());
              rmpc::fuzz::require_located(e.what(), kSourceName);
              return Verdict::kRefused;
            }
          }};
}

}  // namespace

RMPC_FUZZ_ENTRY(make_target)
