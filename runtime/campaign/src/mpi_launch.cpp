// What every build knows of MPI: whether a launcher started this process.
#include <cstdlib>
#include <string_view>

#include "rmpc/campaign/mpi_campaign.h"

namespace rmpc::campaign {

bool MpiCampaign::launched() {
  // OpenMPI's, then PMI's (MPICH, Slurm) names for the job's size.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name); v != nullptr && std::string_view(v) != "1") return true;
  return false;
}

}  // namespace rmpc::campaign
