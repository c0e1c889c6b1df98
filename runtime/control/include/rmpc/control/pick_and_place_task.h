// PickAndPlaceTask: the repetitive task of the scenario, in the arm's Cartesian space. The
// nominal trajectory runs approach, descend, pick, lift, transfer, descend, place, return,
// `cycles` times.
#pragma once

#include <Eigen/Core>

namespace rmpc::control {

struct PickAndPlaceTask {
  Eigen::Vector3d home = Eigen::Vector3d::Zero();   // where each cycle starts and ends (m)
  Eigen::Vector3d pick = Eigen::Vector3d::Zero();   // end effector at the pick (m)
  Eigen::Vector3d place = Eigen::Vector3d::Zero();  // end effector at the place (m)
  double approach_height = 1.0;  // above pick and place, where descending starts (m)
  double dwell = 0.5;            // time held at pick and at place (s)
  int cycles = 1;
};

}  // namespace rmpc::control
