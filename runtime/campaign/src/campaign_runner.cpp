#include "rmpc/campaign/campaign_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>

#include "rmpc/builder/package_builder.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/controller_settings.h"
#include "rmpc/sim/simulator.h"

namespace rmpc::campaign {

struct CampaignRunner::Impl {
  std::optional<builder::BuiltPackage> package;  // when the spec runs the RMPC
};

CampaignRunner::CampaignRunner(const CampaignSpec& spec)
    : spec_(spec), impl_(std::make_unique<Impl>()) {
  if (std::find(spec.controllers.begin(), spec.controllers.end(), "rmpc") == spec.controllers.end())
    return;
  builder::PackageBuildOptions build;
  build.formulation = nlp::Formulation::kWholeArmRmpc;
  impl_->package.emplace(builder::build_package(spec.base.arm, build));
}

CampaignRunner::~CampaignRunner() = default;

RunRecord CampaignRunner::run(const Family& family, std::uint64_t seed,
                              const std::string& controller) const {
  const sim::Scenario sc = run_scenario(spec_, family, seed);
  control::NominalTrajectory trajectory(sc.arm, sc.task);
  const auto record = [&](const sim::RunResult& r) {
    return make_record(family.name, static_cast<std::int64_t>(seed), r, sc,
                       spec_.assumed_max_speed);
  };
  if (controller == "ssm") {
    control::SsmController ssm(sc.arm, std::move(trajectory), sc.ssm, {}, sc.guard);
    return record(sim::Simulator(sc).run(ssm));
  }
  if (controller != "rmpc" || !impl_->package)
    throw std::invalid_argument(fmt::format("controller '{}' is not in the campaign", controller));
  // The scenario's settings: by default the iteration budget, so the run does not depend on the
  // machine.
  control::RmpcController rmpc(sc.arm, std::move(trajectory), impl_->package->library.package(),
                               sim::rmpc_settings(sc));
  return record(sim::Simulator(sc).run(rmpc));
}

}  // namespace rmpc::campaign
