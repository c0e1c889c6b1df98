// RunQueue: the runs a campaign's store lacks, handed out one at a time (in campaign_keys'
// order) to whoever works on them, local threads or MPI ranks, each finished run stored at
// once. The first error stops the handing out; the runs under way still finish and are stored.
// Every member may be called from several threads at once.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "rmpc/campaign/campaign_pool.h"
#include "rmpc/campaign/campaign_runner.h"

namespace rmpc::campaign {

class RunQueue {
 public:
  RunQueue(const CampaignSpec& spec, ResultStore& store,
           std::function<void(const CampaignProgress&)> progress);

  std::optional<RunKey> next();  // nothing once all are handed out or after an error
  void finish(const RunRecord& record);
  void fail(std::exception_ptr error);  // keeps the first

  std::size_t to_do() const { return to_do_.size(); }
  std::size_t done() const;
  // After the work: the first error, if any, is rethrown.
  void rethrow_error() const;

 private:
  std::vector<RunKey> to_do_;
  ResultStore& store_;
  std::function<void(const CampaignProgress&)> progress_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;  // the store, the count, the progress and the error
  std::size_t done_ = 0;
  std::exception_ptr error_;
};

// One worker: runs what the queue hands out until it hands out nothing.
void work_on(const CampaignSpec& spec, const CampaignRunner& runner, RunQueue& queue);

// The family a key names (the reference family included); the key is one of campaign_keys'.
const Family& family_of(const CampaignSpec& spec, const std::string& name);

}  // namespace rmpc::campaign
