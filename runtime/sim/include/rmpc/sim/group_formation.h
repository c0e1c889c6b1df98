// GroupFormation: several objects walking one path of waypoints together, and splitting.
// Side by side, member j walks the leader's path shifted across its first leg by
// (j - (members - 1) / 2) * spacing; in file, member j walks it j * spacing / (first leg's
// speed) seconds later (entering where the leader did). At split_time each member turns its
// velocity by an angle spread evenly over [-split_angle, split_angle] (member 0 the first), at
// the path's acceleration bound, and walks on straight; a member whose angle is 0 keeps to the
// path.
#pragma once

#include <limits>

namespace rmpc::sim {

struct GroupFormation {
  int members = 2;
  bool in_file = false;                                         // false: side by side
  double spacing = 0.8;                                         // (m)
  double split_time = std::numeric_limits<double>::infinity();  // (s), absolute
  double split_angle = 0.0;                                     // (rad)
};

}  // namespace rmpc::sim
