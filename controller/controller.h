// The controller under test as eval/ drives it: Observation in, Command out. It chains the stages
// every tick: predict the state (odometry + IMU), turn a new frame's detections into fruit
// positions and track them, step the mission, fly (SE(3) control and rotor allocation with the
// arm's centre of mass and the held fruit), and command the arm with servo sag compensated.
#pragma once

#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "controller/arm_kinematics.h"
#include "controller/collision_world.h"
#include "controller/command.h"
#include "controller/flight_controller.h"
#include "controller/mission.h"
#include "controller/observation.h"
#include "controller/static_obstacle.h"
#include "controller/target_localisation.h"
#include "controller/target_tracker.h"
#include "controller/vehicle_params.h"

namespace ffd::controller {

struct ControllerConfig {
  FlightGains flight;
  LocalisationParams localisation;
  TrackerParams tracker;
  MissionParams mission;
  double min_detection_score = 0.3;  // detections below this are not localised
  // A box overlapping a higher-scored one of its frame by this IoU or more is a duplicate of it
  // and is dropped before localisation (DuplicateBoxes); 0 keeps every box.
  double duplicate_iou = 0.5;
  // Boxes refused for their depth still update the tracks as bearings (target_tracker.h), and a
  // track is missed only in frames where its fruit should have been seen (ShouldSee). On since
  // the bearing update became a 2-D one (a 3-D update had sent tracks metres away): on the
  // eleventh session's 27 oracle seeds they turned 90 of 108 attempts into 100 of 108
  // (docs/sensing.md).
  bool bearing_updates = true;
  bool visibility_aware_misses = true;
};

class Controller {
 public:
  // `obstacles`: the scene's known static structure, for approach planning.
  Controller(const VehicleParams& vehicle, const ControllerConfig& config,
             const std::vector<StaticObstacle>& obstacles = {});

  Command Update(const Observation& observation);

  const Mission& mission() const { return mission_; }
  const TargetTracker& tracker() const { return tracker_; }
  const FlightOutput& last_flight() const { return last_flight_; }
  const RigidState& state_estimate() const { return state_; }
  // The boxes of the last frame processed, in the order of Observation::detections, and that
  // frame's capture time (-1 before the first).
  const std::vector<BoxDiagnostic>& last_boxes() const { return last_boxes_; }
  double last_frame_time() const { return last_frame_time_; }

 private:
  VehicleParams vehicle_;
  ControllerConfig config_;
  std::unique_ptr<CollisionWorld> world_;
  FlightController flight_;
  ArmKinematics arm_;
  TargetTracker tracker_;
  Mission mission_;
  // The odometry at `time` from the recent estimates: detections arrive after the detector's
  // latency and are placed with the pose at their frame's capture, as a real vehicle buffers its
  // own estimates for this.
  const RigidState& OdometryAt(double time) const;

  RigidState state_;
  FlightOutput last_flight_;
  double last_frame_time_ = -1;
  std::vector<BoxDiagnostic> last_boxes_;
  std::deque<std::pair<double, RigidState>> odometry_history_;  // (time, estimate), oldest first
};

}  // namespace ffd::controller
