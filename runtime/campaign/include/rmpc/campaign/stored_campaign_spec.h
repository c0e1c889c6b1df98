// stored_campaign_spec: the spec a results file was made from, for reading the results back
// (rmpc report --campaign): the stored spec text parsed again with its `base` resolved against
// the stored spec file's folder, and checked against the files on disk now, so that the
// statistics and the replays are of the runs stored.
#pragma once

#include <filesystem>
#include <vector>

#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/result_store.h"
#include "rmpc/campaign/run_record.h"

namespace rmpc::campaign {

// Throws std::runtime_error naming the store and the file when the store has no spec file
// recorded, when the spec does not parse there (its error, located in the spec file), when the
// base scenario file's text differs from the stored one, or when the base scenario's arm is no
// longer the one the runs were made with (its arm file changed).
CampaignSpec stored_campaign_spec(const ResultStore& store);

// Throws std::runtime_error naming the store and the run when a stored run is not one of the
// spec's (a family or controller it does not list, a seed outside its range): rmpc campaign
// stores no other, so the file was altered.
void check_stored_runs(const CampaignSpec& spec, const std::vector<RunRecord>& records,
                       const std::filesystem::path& store_file);

}  // namespace rmpc::campaign
