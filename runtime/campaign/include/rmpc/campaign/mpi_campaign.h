// MpiCampaign: a campaign's runs across the ranks of an MPI job (`mpirun -np K rmpc campaign
// ...`). Rank 0 holds the store and hands the runs out one at a time, in campaign_keys' order,
// to its own worker threads and to the other ranks' ones; each of those sends its record back
// as it finishes, and rank 0 stores it at once. Since every run is a pure function of its key,
// the rows are those of a threaded run, and a job killed at any point resumes like one.
// MPI (OpenMPI from Debian) is optional: without it, available() is false and the constructor
// throws, so that a job started by mpirun never has every rank run the whole campaign.
#pragma once

#include <cstddef>
#include <functional>

#include "rmpc/campaign/campaign_pool.h"
#include "rmpc/campaign/campaign_runner.h"
#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/result_store.h"

namespace rmpc::campaign {

class MpiCampaign {
 public:
  static bool available();  // built with MPI
  // Whether an MPI launcher started this process as one of several ranks (its environment).
  static bool launched();

  // MPI_Init_thread; throws std::runtime_error without MPI, or when it cannot serialise calls
  // from several threads.
  MpiCampaign();
  ~MpiCampaign();  // MPI_Finalize
  MpiCampaign(const MpiCampaign&) = delete;
  MpiCampaign& operator=(const MpiCampaign&) = delete;

  int rank() const;
  int size() const;
  int ranks_on_node() const;  // the ranks sharing this machine, this one included
  // A collective (every rank calls it): whether every rank passed true. Ranks that depend on
  // each other agree this way first, so that an error on one never leaves the others waiting.
  bool all(bool ok) const;

  // A collective: the runs the store lacks, on `workers` threads per rank (>= 1). `store` and
  // `progress` are rank 0's (nullptr elsewhere). Throws on every rank when a rank read another
  // spec or base scenario; rank 0 rethrows the first run's error, as run_campaign does. Returns
  // the runs this rank stored (rank 0) or ran (the others).
  std::size_t run(const CampaignSpec& spec, const CampaignRunner& runner, ResultStore* store,
                  int workers, const std::function<void(const CampaignProgress&)>& progress) const;
};

}  // namespace rmpc::campaign
