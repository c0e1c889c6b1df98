// run_campaign: the runs of a campaign not yet in its store, on a pool of worker threads. Work
// is handed out one run at a time in campaign_keys' order; each finished run is inserted at once,
// in its own transaction. Since every run is a pure function of its key, the rows do not depend on
// the number of workers or on which worker ran what.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "rmpc/campaign/campaign_runner.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/result_store.h"

namespace rmpc::campaign {

// Every run of the spec: the reference runs (one per controller), then the spec's order.
std::vector<RunKey> campaign_keys(const CampaignSpec& spec);

struct CampaignProgress {
  std::size_t done = 0;   // runs finished by this call
  std::size_t to_do = 0;  // runs this call had to do
  double elapsed_s = 0.0;
};

// Runs what the store lacks on `workers` threads (>= 1) and returns how many it ran;
// `progress` is called (from one thread at a time) after each run. The first run to throw
// stops the pool once the runs under way finish (they are stored) and is rethrown.
std::size_t run_campaign(const CampaignSpec& spec, const CampaignRunner& runner, ResultStore& store,
                         int workers,
                         const std::function<void(const CampaignProgress&)>& progress = {});

}  // namespace rmpc::campaign
