// PlausibilityCheck: what an input a parser accepted must satisfy, by the project's own ranges
// (config::limits): a value a parser takes although it is outside them is a silent acceptance,
// reported as a fuzz failure naming the value. Only the broad, documented ranges are checked
// (finite, sign, upper bounds), never a parser's finer cross-field rules.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rmpc/config/arm_config.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/sim/run_result.h"
#include "rmpc/sim/scenario.h"

namespace rmpc::fuzz {

class PlausibilityCheck {
 public:
  // Each throws FuzzFailure("accepted ...: <what>, allowed <range>") on the first value out of
  // range.
  static void arm(const config::ArmConfig& a);
  static void scenario(const sim::Scenario& s);
  static void run(const sim::RunResult& r);

 private:
  explicit PlausibilityCheck(std::string_view what) : what_(what) {}
  // The optional tables [faults], [guard] and [solver].
  static void faults(const PlausibilityCheck& c, const sim::Scenario& s);
  void in(std::string_view key, double v, const config::PlausibleRange& range) const;
  void at_most(std::string_view key, double v, double most) const;
  void finite(std::string_view key, double v) const;
  [[noreturn]] void fail(std::string_view key, const std::string& value,
                         const std::string& allowed) const;

  std::string what_;
};

}  // namespace rmpc::fuzz
