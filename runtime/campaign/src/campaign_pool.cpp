#include "rmpc/campaign/campaign_pool.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "run_queue.h"

namespace rmpc::campaign {

std::vector<RunKey> campaign_keys(const CampaignSpec& spec) {
  std::vector<RunKey> keys;
  for (const std::string& c : spec.controllers)
    keys.emplace_back(kReferenceFamily, static_cast<std::int64_t>(spec.first_seed), c);
  for (const Family& f : spec.families)
    for (int i = 0; i < spec.seeds; ++i)
      for (const std::string& c : spec.controllers)
        keys.emplace_back(f.name, static_cast<std::int64_t>(spec.first_seed + i), c);
  return keys;
}

std::size_t run_campaign(const CampaignSpec& spec, const CampaignRunner& runner, ResultStore& store,
                         int workers,
                         const std::function<void(const CampaignProgress&)>& progress) {
  if (workers < 1) throw std::invalid_argument("run_campaign: needs at least one worker");
  RunQueue queue(spec, store, progress);
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(workers),
                                              std::max<std::size_t>(queue.to_do(), 1));
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  for (std::size_t w = 1; w < n; ++w) pool.emplace_back([&] { work_on(spec, runner, queue); });
  work_on(spec, runner, queue);  // the calling thread is a worker too
  for (std::thread& t : pool) t.join();
  queue.rethrow_error();
  return queue.done();
}

}  // namespace rmpc::campaign
