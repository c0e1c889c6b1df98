#include "scenario_source.h"

#include <fmt/format.h>

#include <algorithm>

#include "rmpc/campaign/campaign_spec.h"

namespace rmpc::cli {

bool ScenarioSource::read(FlagReader& r) {
  const std::string_view f = r.flag();
  if (f == "--scenario")
    scenario_ = r.value();
  else if (f == "--spec")
    spec_ = r.value();
  else if (f == "--family")
    family_ = r.value();
  else if (f == "--seed")
    seed_ = r.unsigned_integer();
  else
    return false;
  return true;
}

void ScenarioSource::check() const {
  if (!scenario_.empty() && !spec_.empty())
    throw UsageError(
        "give either --scenario FILE or --spec FILE --family NAME --seed S (a campaign's run), "
        "not both");
  if (spec_.empty()) {
    if (scenario_.empty())
      throw UsageError("--scenario FILE (or --spec FILE --family NAME --seed S) is required");
    if (family_) throw UsageError("--family needs --spec (a campaign spec file)");
    if (seed_ && seed_with_scenario_ == SeedWithScenario::kRefused)
      throw UsageError(
          "--seed goes with --spec here: a run file made with --scenario holds its seed");
    return;
  }
  if (!family_) throw UsageError("--spec needs --family NAME (one of the spec's families)");
  if (!seed_) throw UsageError("--spec needs --seed S (the campaign run's seed)");
}

sim::Scenario ScenarioSource::load(std::string_view controller) const {
  const bool monitored = campaign::base_controller(controller) != controller;
  if (spec_.empty() && monitored)
    throw UsageError(fmt::format(
        "--controller {} replays a campaign's run (--spec); with --scenario the file's own "
        "[monitor] table turns the safety monitor on",
        controller));
  if (spec_.empty()) {
    sim::Scenario sc = sim::load_scenario(scenario_);
    return seed_ ? sim::reseeded(sc, *seed_) : sc;
  }
  const campaign::CampaignSpec spec = campaign::load_campaign_spec(spec_);
  if (*family_ == campaign::kReferenceFamily)
    return campaign::run_scenario(spec, campaign::reference_family(), *seed_, controller);
  const auto f = std::find_if(spec.families.begin(), spec.families.end(),
                              [&](const campaign::Family& x) { return x.name == *family_; });
  if (f == spec.families.end()) {
    std::string known;
    for (const campaign::Family& x : spec.families) known += fmt::format("{}, ", x.name);
    throw UsageError(
        fmt::format("--family '{}' is not a family of {}; its families: {}'{}' (the "
                    "reference runs, with no objects)",
                    *family_, spec_.string(), known, campaign::kReferenceFamily));
  }
  return campaign::run_scenario(spec, *f, *seed_, controller);
}

std::string ScenarioSource::describe() const {
  if (spec_.empty()) return fmt::format("the scenario {}", scenario_.string());
  return fmt::format("run {}/{} of the campaign {}", family_.value_or("?"), seed_.value_or(0),
                     spec_.string());
}

}  // namespace rmpc::cli
