// RunResult: the record of one closed-loop run: one Sample per control sample, the true objects
// at each sample, the collision episodes, the fault events and the summary.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rmpc/control/command.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/sim/run_event.h"
#include "rmpc/sim/run_summary.h"

namespace rmpc::sim {

// Sample k covers [t, t + dt): the state at t, the command held over it, P4 at t and the smallest
// whole-arm clearance over the interval (its sub-step checks, both ends included).
struct Sample {
  double t = 0.0;
  model::Joints<double> x = model::Joints<double>::Zero();
  model::Joints<double> u = model::Joints<double>::Zero();
  control::Mode mode = control::Mode::kNominal;
  bool fallback = false;
  control::FallbackCause cause = control::FallbackCause::kNone;  // why, when fallback
  control::StopCause stop_cause = control::StopCause::kNone;     // why, when stopped
  bool solved = false;
  double solve_ms = 0.0;
  double solve_cpu_ms = 0.0;  // not in the run file
  int iterations = 0;
  control::Command::BackgroundSolve background;  // not in the run file
  Eigen::Vector3d p4 = Eigen::Vector3d::Zero();
  double clearance = 0.0;  // (m), +inf when no object is present
};

// An object's truth at a sample.
struct ObjectState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double height = 0.0;
  bool present = false;
};

// A contact episode of the arm with one object: from the first check with clearance <= 0 to the
// first check after it with clearance > 0 (or the end of the run).
struct CollisionEvent {
  int object_id = 0;
  double t_begin = 0.0;  // (s)
  double t_end = 0.0;    // (s) last check in contact
  double deepest = 0.0;  // the smallest clearance during the episode (m)
  // The arm stood still (a zero command) when the contact began: the object walked into a
  // stopped arm, as under a protective stop. Moving objects here do not react to the arm.
  bool arm_stopped = false;
  // No controller could have avoided it (decided from the true states): the object's edge was
  // inside the column about the base that the arm can never leave (its retract radius plus the
  // links' radius), or it touched the arm sooner after it could first be seen than the sensor's
  // delay_max plus a sample, the quickest any stop can follow it.
  bool unavoidable = false;
};

// The RMPC's plan at one sample: the planned end-effector path over the horizon (P4 at steps
// 1..N after the sample).
struct PlanRecord {
  std::size_t sample = 0;  // index into RunResult::samples
  std::vector<Eigen::Vector3d> p4;
};

struct RunResult {
  std::filesystem::path file;  // the CSV it was read from (read_run_csv); empty for a run made here
  std::string controller;      // Controller::name()
  // What the run was made from, written into its CSV so tools can check they are given the same
  // scenario and arm (config::arm_fingerprint).
  std::string scenario;
  std::string arm;
  std::string arm_fingerprint;
  double dt = 0.0;               // (s)
  double link_radius = 0.0;      // (m)
  std::size_t object_count = 0;  // the scenario's objects, in its order (index = id)
  // The [random] seed its drawn objects came from (rmpc simulate --seed); absent in a file
  // written before the seed was recorded.
  std::optional<std::uint64_t> seed;
  std::vector<Sample> samples;
  std::vector<ObjectState> objects;  // samples.size() * object_count, sample-major
  std::vector<CollisionEvent> collisions;
  std::vector<PlanRecord> plans;  // the samples at which the controller reported a plan
  std::vector<RunEvent> events;   // the fault events, in time order
  double t_final = 0.0;           // (s) when the run ended
  model::Joints<double> x_final = model::Joints<double>::Zero();
  RunSummary summary;

  const ObjectState& object(std::size_t sample, std::size_t i) const {
    return objects[sample * object_count + i];
  }
};

}  // namespace rmpc::sim
