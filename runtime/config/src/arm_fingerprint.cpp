#include "rmpc/config/arm_fingerprint.h"

#include <fmt/format.h>

#include <string_view>

#include "rmpc/config/fnv1a.h"

namespace rmpc::config {

std::string arm_fingerprint(const ArmConfig& a) {
  fmt::memory_buffer text;
  auto out = std::back_inserter(text);
  fmt::format_to(out, "{}|{}|{}|{}", a.name, a.links.l1, a.links.l2, a.links.l3);
  for (const JointBounds* b : {&a.joint_bounds, &a.rate_bounds})
    for (const Interval& i : b->as_array()) fmt::format_to(out, "|{}|{}", i.lower, i.upper);
  for (double acc : a.acceleration_bounds) fmt::format_to(out, "|{}", acc);
  fmt::format_to(out, "|{}|{}|{}|{}|{}|{}|{}", a.r_arm, a.z_min, a.z_max, a.delta_v, a.delta_z,
                 a.dt, a.horizon);
  for (double w : a.weights) fmt::format_to(out, "|{}", w);
  fmt::format_to(out, "|{}|{}", a.slack_max, a.progress_weight);

  return fmt::format("{:016x}", fnv1a(std::string_view(text.data(), text.size())));
}

}  // namespace rmpc::config
