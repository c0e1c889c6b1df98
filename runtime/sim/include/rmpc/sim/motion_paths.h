// The paths of the scenario's motion models, as MotionSegments (cylinder.h), and the reactive
// objects' step. Each path keeps within the speed and acceleration bounds it is given.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/cylinder.h"
#include "rmpc/sim/group_formation.h"
#include "rmpc/sim/motion_segment.h"
#include "rmpc/sim/walker_motion.h"
#include "rmpc/sim/waypoint.h"

namespace rmpc::sim {

// From `start` at rest at t_start through the waypoints: on each leg it speeds up at a_max to
// the leg's speed (or as far as half the leg allows), brakes at a_max to stop at the waypoint,
// stands there for its pause, and stands at the last one for good.
std::vector<MotionSegment> waypoint_path(const Eigen::Vector2d& start, double t_start,
                                         std::span<const Waypoint> waypoints, double a_max);

// A stochastic walker (WalkerMotion) from `start` at its mean velocity at t_start until `until`.
std::vector<MotionSegment> walker_path(const Eigen::Vector2d& start, double t_start, double until,
                                       const WalkerMotion& walker, double top_speed, double a_max,
                                       std::uint64_t seed);

// The members of a group whose leader (ids from leader.id on) walks `waypoints` from
// leader.p0 at leader.t_start (GroupFormation).
std::vector<Cylinder> group_members(const Cylinder& leader, std::span<const Waypoint> waypoints,
                                    const GroupFormation& formation);

// Extends a reactive object's path by the sample [t, t + dt) from the arm's pose at t: a
// segment of constant acceleration from its position and velocity at t.
void step_reaction(Cylinder& c, double t, double dt, const model::ArmPoints<double>& arm);

// The largest speed and acceleration along a path (m/s, m/s^2): at the segments' ends, where a
// constant acceleration has its extremes.
double path_top_speed(std::span<const MotionSegment> path, double t_end);
double path_top_acceleration(std::span<const MotionSegment> path);

}  // namespace rmpc::sim
