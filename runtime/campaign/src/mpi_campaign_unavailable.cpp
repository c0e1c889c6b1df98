// MpiCampaign in a build without MPI: refused, naming what to install.
#include <stdexcept>

#include "rmpc/campaign/mpi_campaign.h"

namespace rmpc::campaign {
namespace {

[[noreturn]] void unavailable() {
  throw std::runtime_error(
      "this rmpc was built without MPI, so under mpirun every rank would run the whole campaign: "
      "run it without mpirun (--workers K), or install libopenmpi-dev and build again");
}

}  // namespace

bool MpiCampaign::available() {
  return false;
}
MpiCampaign::MpiCampaign() {
  unavailable();
}
MpiCampaign::~MpiCampaign() = default;
int MpiCampaign::rank() const {
  unavailable();
}
int MpiCampaign::size() const {
  unavailable();
}
int MpiCampaign::ranks_on_node() const {
  unavailable();
}
bool MpiCampaign::all(bool) const {
  unavailable();
}
std::size_t MpiCampaign::run(const CampaignSpec&, const CampaignRunner&, ResultStore*, int,
                             const std::function<void(const CampaignProgress&)>&) const {
  unavailable();
}

}  // namespace rmpc::campaign
