// SafetyMonitor: an independent check between a controller and the arm, in the spirit of
// ISO/TS 15066's protective separation distance. From the latest valid measurements it keeps each
// object's reachable set: a disc about the last valid measured position whose radius grows at
// MonitorSettings::object_speed, whatever velocity was measured. A command passes if the arm,
// moving by it for one sample and then stopping (through the assumed actuator lag), stays clear
// of every reachable set until it stands; or if, wherever it does not, it stays clearer than
// stopping now would. Otherwise the monitor slows the command (to a half, a quarter or an eighth
// of it) where that passes, and replaces it by a stop where nothing does.
//
// An object no longer measured is kept until its reachable set reaches beyond the detection
// circle: then it may have left, which a working sensor cannot tell from a dropout.
//
// It shares nothing with the controllers' prediction: its own measurement checks (finite, no jump
// beyond the speed bound, no stale repeat), its own geometry (a lower bound of each link's
// distance to each object's cylinder) and its own model of the stop.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rmpc/control/measurement.h"
#include "rmpc/model/arm_kinematics.h"
#include "rmpc/safety/monitor_settings.h"

namespace rmpc::safety {

struct MonitorVerdict {
  model::Joints<double> u = model::Joints<double>::Zero();  // the command to apply
  bool intervened = false;  // u is not the controller's command but scale times it
  double scale = 1.0;       // 0.5, 0.25 or 0.125 when slowed, 0 when stopped
  int object = -1;          // the object whose reachable set decided it, when intervened
};

class SafetyMonitor {
 public:
  // dt: the sample time; detection_radius: objects beyond it are not measured, so a track that
  // leaves it is forgotten.
  SafetyMonitor(const model::LinkLengths& links, double link_radius, double dt,
                double detection_radius, const MonitorSettings& settings);

  // The command to apply at measurement m when the controller commands u. Call once per sample.
  MonitorVerdict check(const control::Measurement& m, const model::Joints<double>& u);

  // A lower bound of the clearance (m) between the arm at joints q and the solid vertical cylinder
  // of axis c, radius r and height h: negative inside (then a signed depth, still a bound).
  double clearance_bound(const model::Joints<double>& q, const Eigen::Vector2d& c, double r,
                         double h) const;

 private:
  // One hypothesis of where an object is: its last valid report. An id may hold two while a
  // report that jumps waits for a second to confirm it (an outlier) or the old one (a relocation).
  struct Track {
    int id = 0;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // only to tell a frozen report
    double height = 0.0, radius = 0.0;
    double t_measured = 0.0;  // (s)
    int reports = 0;          // consistent reports so far
    bool reported = false;    // in the latest measurement (if only as a repeat)
  };
  struct Path;

  void update_tracks(const control::Measurement& m);
  void take(const control::ObjectMeasurement& o, double t_measured);
  Path path(const model::Joints<double>& x, const model::Joints<double>& u, double t) const;
  // Whether the command u passes (see above); object: the track deciding where it does not.
  bool passes(const control::Measurement& m, const model::Joints<double>& u, const Path& stopping,
              int* object) const;
  // The least clearance bound over the tracks at the path's point j, and the track deciding it.
  double least_clearance(const Path& p, int j, int* object) const;

  model::LinkLengths links_;
  double link_radius_, dt_, detection_radius_;
  MonitorSettings settings_;
  model::Joints<double> lever_;  // how far a point of the arm moves per radian of each joint (m)
  model::Joints<double> rate_ = model::Joints<double>::Zero();  // the modelled actual rates
  std::vector<Track> tracks_;
};

}  // namespace rmpc::safety
