// ScenarioSource: where the scenario of simulate, report and validate comes from: a scenario file
// (--scenario FILE), or one run of a campaign (--spec FILE --family NAME --seed S), the scenario
// exactly as rmpc campaign ran it (campaign::run_scenario), so that any stored run replays bit
// for bit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "cli_command.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::cli {

class ScenarioSource {
 public:
  // What --seed means with --scenario: for simulate it draws the file's random objects anew; for
  // report and validate a run's file holds its seed, so it is refused there.
  enum class SeedWithScenario { kReseeds, kRefused };

  explicit ScenarioSource(SeedWithScenario seed) : seed_with_scenario_(seed) {}

  // Consumes the flag `r` is at when it is --scenario, --spec, --family or --seed; returns
  // whether it was one of them.
  bool read(FlagReader& r);
  // Throws UsageError unless exactly one source is given, complete: --scenario, or --spec with
  // --family and --seed.
  void check() const;
  // The scenario (check() first). Throws the loaders' errors (naming the file), and UsageError
  // for a family the spec does not define (naming those it does). The reference runs' family
  // (campaign::kReferenceFamily) is one of every spec's. `controller`: the campaign's controller
  // whose run it is, "rmpc+monitor" or "ssm+monitor" adding the spec's monitor (UsageError with
  // --scenario, whose own [monitor] table decides).
  sim::Scenario load(std::string_view controller = {}) const;
  // "the scenario FILE" or "run family/seed of the campaign FILE", for messages.
  std::string describe() const;

 private:
  SeedWithScenario seed_with_scenario_;
  std::filesystem::path scenario_, spec_;
  std::optional<std::string> family_;
  std::optional<std::uint64_t> seed_;
};

}  // namespace rmpc::cli
