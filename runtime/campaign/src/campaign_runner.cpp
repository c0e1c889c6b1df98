#include "rmpc/campaign/campaign_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "rmpc/builder/package_builder.h"
#include "rmpc/campaign/closed_loop_run.h"

namespace rmpc::campaign {

struct CampaignRunner::Impl {
  std::optional<builder::BuiltPackage> package;  // when the spec runs the RMPC
};

CampaignRunner::CampaignRunner(const CampaignSpec& spec, builder::PackageBuildOptions build)
    : spec_(spec), impl_(std::make_unique<Impl>()) {
  if (std::none_of(spec.controllers.begin(), spec.controllers.end(),
                   [](const std::string& c) { return base_controller(c) == "rmpc"; }))
    return;
  build.formulation = nlp::Formulation::kWholeArmRmpc;
  impl_->package.emplace(builder::build_package(spec.base.arm, build));
}

CampaignRunner::~CampaignRunner() = default;

RunRecord CampaignRunner::run(const Family& family, std::uint64_t seed,
                              const std::string& controller) const {
  const sim::Scenario sc = run_scenario(spec_, family, seed, controller);
  const std::string_view runs = base_controller(controller);
  if (runs == "rmpc" && !impl_->package)
    throw std::invalid_argument(fmt::format("controller '{}' is not in the campaign", controller));
  const sim::RunResult r =
      closed_loop_run(runs, sc, impl_->package ? &impl_->package->library.package() : nullptr);
  RunRecord record =
      make_record(family.name, static_cast<std::int64_t>(seed), r, sc, spec_.assumed_max_speed);
  record.controller = controller;  // "+monitor" included: the run's key
  return record;
}

}  // namespace rmpc::campaign
