#include "rmpc/campaign/campaign_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace rmpc::campaign {

namespace {

const Family& family_of(const CampaignSpec& spec, const std::string& name) {
  if (name == kReferenceFamily) return reference_family();
  return *std::find_if(spec.families.begin(), spec.families.end(),
                       [&](const Family& f) { return f.name == name; });
}

}  // namespace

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
  const std::vector<RunKey> finished = store.finished();
  const std::set<RunKey> have(finished.begin(), finished.end());
  std::vector<RunKey> to_do;
  for (RunKey& k : campaign_keys(spec))
    if (!have.count(k)) to_do.push_back(std::move(k));

  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // the store, the progress and the first error
  std::exception_ptr error;
  std::size_t done = 0;
  const auto work = [&] {
    for (std::size_t i; !stop && (i = next.fetch_add(1)) < to_do.size();) {
      const auto& [family_name, seed, controller] = to_do[i];
      try {
        const RunRecord r =
            runner.run(family_of(spec, family_name), static_cast<std::uint64_t>(seed), controller);
        const std::lock_guard<std::mutex> lock(mutex);
        store.insert(r);
        ++done;
        if (progress)
          progress({done, to_do.size(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(workers),
                                                       std::max<std::size_t>(to_do.size(), 1)));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int w = 1; w < n; ++w) pool.emplace_back(work);
  work();  // the calling thread is a worker too
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return done;
}

}  // namespace rmpc::campaign
