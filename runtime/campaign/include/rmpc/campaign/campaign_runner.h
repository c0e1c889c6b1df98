// CampaignRunner: one run of a campaign, a pure function of (family, seed, controller) and the
// spec's base scenario: the scenario drawn (run_scenario), the controller made afresh, the
// closed loop simulated, the record made. The RMPC's solver package is built (or loaded from
// the cache) once, for the base scenario's arm, and shared by every run; run() may be called
// from several threads at once.
#pragma once

#include <memory>
#include <string>

#include "rmpc/builder/package_builder.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/run_record.h"

namespace rmpc::campaign {

class CampaignRunner {
 public:
  // build: where and how the package is built (its formulation is whole-arm-rmpc), e.g. with an
  // on_build that tells the user why the first run waits.
  explicit CampaignRunner(const CampaignSpec& spec, builder::PackageBuildOptions build = {});
  ~CampaignRunner();
  CampaignRunner(const CampaignRunner&) = delete;
  CampaignRunner& operator=(const CampaignRunner&) = delete;

  // controller: "rmpc" or "ssm" (std::invalid_argument otherwise).
  RunRecord run(const Family& family, std::uint64_t seed, const std::string& controller) const;

 private:
  struct Impl;
  const CampaignSpec& spec_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpc::campaign
