// campaign_report_json: the data of a campaign's HTML report (rmpc report --campaign), as one JSON
// document that report/src/campaign.js draws: the campaign (its name, the spec and base scenario
// texts as stored, the spec file), the statistics per family and controller
// (campaign::campaign_statistics, the figures rmpc campaign prints, the reference runs' first),
// and every run: its key, its
// figures, its completion time over the baseline's (same family and seed) and the commands that
// replay it into a run report.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/run_record.h"

namespace rmpc::report {

struct CampaignReportOptions {
  std::string title;
  std::filesystem::path store_file;  // the results file, as named on the command line
  std::filesystem::path spec_file;   // absolute: the replay commands name it
  bool same_build = true;            // false: another build of rmpc ran the campaign
};

// The shell commands that replay one run: rmpc simulate into <family>-<seed>-<controller>.csv
// (no-objects-... for a reference run), then rmpc report of that file into the .html of the
// same name.
struct ReplayCommands {
  std::string simulate, report;
};
ReplayCommands replay_commands(const std::filesystem::path& spec_file,
                               const campaign::RunRecord& run);

std::string campaign_report_json(const campaign::CampaignSpec& spec,
                                 std::span<const campaign::RunRecord> records,
                                 const CampaignReportOptions& options);

}  // namespace rmpc::report
