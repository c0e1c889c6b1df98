#include "rmpc/sim/time_lost.h"

namespace rmpc::sim {

Scenario without_objects(const Scenario& s) {
  Scenario out = s;
  out.objects.clear();
  out.listed_objects = 0;
  out.random.count = 0;
  out.random.motion.reset();
  return out;
}

std::optional<double> lost_ratio(double rmpc_lost, double ssm_lost) {
  if (!(ssm_lost >= kLostRatioMinimum)) return std::nullopt;
  return rmpc_lost / ssm_lost;
}

}  // namespace rmpc::sim
