#include "rmpc/control/station_watch.h"

#include <cmath>
#include <cstddef>

namespace rmpc::control {

std::optional<StationWatch::Bound> StationWatch::bound_for(const NominalTrajectory& nominal,
                                                           double s) {
  const auto& segments = nominal.segments();
  const NominalTrajectory::Segment& seg = nominal.segment(s);
  const auto i = static_cast<std::size_t>(&seg - segments.data());
  switch (seg.phase) {
    case Phase::kApproach:
      return Bound{Phase::kPick, true};
    case Phase::kTransfer:
      return Bound{Phase::kPlace, true};
    case Phase::kPick:
    case Phase::kPlace:
      return Bound{seg.phase, false};
    case Phase::kDescend:  // to the station after it
      return i + 1 < segments.size() ? std::optional(Bound{segments[i + 1].phase, false})
                                     : std::nullopt;
    case Phase::kLift:  // from the station before it
      return i > 0 ? std::optional(Bound{segments[i - 1].phase, false}) : std::nullopt;
    case Phase::kReturn:
      break;
  }
  return std::nullopt;
}

const std::optional<Blockage>& StationWatch::update(const NominalTrajectory& nominal, double t,
                                                    double s, const ClockHolder& holder) {
  if (held_since_ && std::abs(s - held_at_) >= kResume) {
    held_since_.reset();
    blocked_.reset();
  }
  if (!held_since_) {
    held_since_ = t;
    held_at_ = s;
  }
  if (blocked_ || holder.object < 0 || t - *held_since_ < kHold - 1e-9) return blocked_;
  const std::optional<Bound> bound = bound_for(nominal, s);
  if (!bound) return blocked_;
  const Eigen::Vector3d& station =
      bound->station == Phase::kPick ? nominal.task().pick : nominal.task().place;
  const bool on_station = (station.head<2>() - holder.centre).norm() <= holder.radius;
  if (bound->transit && !on_station) return blocked_;
  blocked_ = Blockage{holder.object, bound->station, t, on_station};
  return blocked_;
}

}  // namespace rmpc::control
