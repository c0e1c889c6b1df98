#include "rmpc/campaign/stored_campaign_spec.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>

#include "rmpc/campaign/campaign_pool.h"
#include "rmpc/config/arm_fingerprint.h"

namespace rmpc::campaign {

CampaignSpec stored_campaign_spec(const ResultStore& store) {
  const std::string file = store.file().string();
  const CampaignIdentity id = store.identity();
  const std::filesystem::path spec_file = store.spec_file();
  if (spec_file.empty())
    throw std::runtime_error(fmt::format(
        "{}: the campaign's spec file is not recorded in it: run rmpc campaign on it again", file));
  CampaignSpec spec;
  try {
    spec = parse_campaign_spec(id.spec_text, spec_file.string(), spec_file.parent_path());
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: its stored spec (of {}) no longer reads: {}", file,
                                         spec_file.string(), e.what()));
  }
  if (spec.base_text != id.base_text)
    throw std::runtime_error(fmt::format(
        "{}: the base scenario {} has changed since the campaign ran (its text is not the one "
        "stored): the statistics and replays would not be of these runs; restore that file",
        file, spec.base_file.string()));
  if (config::arm_fingerprint(spec.base.arm) != id.arm_fingerprint)
    throw std::runtime_error(fmt::format(
        "{}: the arm {} of the base scenario {} has changed since the campaign ran (arm "
        "fingerprint {}, stored {}): restore that file",
        file, spec.base.arm_file.string(), spec.base_file.string(),
        config::arm_fingerprint(spec.base.arm), id.arm_fingerprint));
  return spec;
}

void check_stored_runs(const CampaignSpec& spec, const std::vector<RunRecord>& records,
                       const std::filesystem::path& store_file) {
  const std::vector<RunKey> keys = campaign_keys(spec);
  const std::set<RunKey> listed(keys.begin(), keys.end());
  for (const RunRecord& r : records)
    if (!listed.contains({r.family, r.seed, r.controller})) {
      std::vector<std::string> families;
      for (const Family& f : spec.families) families.push_back(f.name);
      throw std::runtime_error(fmt::format(
          "{}: holds a run (family '{}', seed {}, controller '{}') that is not one of its spec's "
          "(families {}, seeds {} to {}, controllers {}, and the reference runs): the file was "
          "altered",
          store_file.string(), r.family, r.seed, r.controller, fmt::join(families, ", "),
          spec.first_seed, spec.first_seed + static_cast<std::uint64_t>(spec.seeds) - 1,
          fmt::join(spec.controllers, ", ")));
    }
}

}  // namespace rmpc::campaign
