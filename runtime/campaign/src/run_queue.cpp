#include "run_queue.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <utility>

namespace rmpc::campaign {

RunQueue::RunQueue(const CampaignSpec& spec, ResultStore& store,
                   std::function<void(const CampaignProgress&)> progress)
    : store_(store), progress_(std::move(progress)) {
  const std::vector<RunKey> finished = store.finished();
  const std::set<RunKey> have(finished.begin(), finished.end());
  for (RunKey& k : campaign_keys(spec))
    if (!have.count(k)) to_do_.push_back(std::move(k));
}

std::optional<RunKey> RunQueue::next() {
  if (stop_) return std::nullopt;
  const std::size_t i = next_.fetch_add(1);
  if (i >= to_do_.size()) return std::nullopt;
  return to_do_[i];
}

void RunQueue::finish(const RunRecord& record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  store_.insert(record);
  ++done_;
  if (progress_)
    progress_({done_, to_do_.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count()});
}

void RunQueue::fail(std::exception_ptr error) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!error_) error_ = std::move(error);
  stop_ = true;
}

std::size_t RunQueue::done() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

void RunQueue::rethrow_error() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

void work_on(const CampaignSpec& spec, const CampaignRunner& runner, RunQueue& queue) {
  while (const std::optional<RunKey> key = queue.next()) {
    const auto& [family, seed, controller] = *key;
    try {
      queue.finish(
          runner.run(family_of(spec, family), static_cast<std::uint64_t>(seed), controller));
    } catch (...) {
      queue.fail(std::current_exception());
    }
  }
}

const Family& family_of(const CampaignSpec& spec, const std::string& name) {
  if (name == kReferenceFamily) return reference_family();
  const auto f = std::find_if(spec.families.begin(), spec.families.end(),
                              [&](const Family& x) { return x.name == name; });
  if (f == spec.families.end())
    throw std::invalid_argument("campaign '" + spec.name + "' has no family '" + name + "'");
  return *f;
}

}  // namespace rmpc::campaign
