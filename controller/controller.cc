#include "controller/controller.h"

#include "controller/centre_of_mass.h"

namespace ffd::controller {
namespace {
constexpr double kHistory = 1.0;  // s of odometry kept: far more than any detector latency
}  // namespace

Controller::Controller(const VehicleParams& vehicle, const ControllerConfig& config,
                       const std::vector<StaticObstacle>& obstacles)
    : vehicle_(vehicle),
      config_(config),
      world_(obstacles.empty() ? nullptr : std::make_unique<CollisionWorld>(obstacles)),
      flight_(vehicle, config.flight),
      arm_(vehicle),
      tracker_(config.tracker),
      mission_(vehicle, config.mission, world_.get()) {}

Command Controller::Update(const Observation& obs) {
  // State: the odometry predicted over its latency with the IMU.
  state_ = flight_.Predict(obs.odometry, obs.imu);
  odometry_history_.emplace_back(obs.time, obs.odometry);
  while (odometry_history_.size() > 1 && odometry_history_.front().first < obs.time - kHistory)
    odometry_history_.pop_front();

  // Perception: each new frame's detections to world points, then one tracker update per frame.
  if (obs.camera.valid() && obs.camera.time > last_frame_time_) {
    last_frame_time_ = obs.camera.time;
    const RigidState pose = OdometryAt(obs.camera.time);
    TrackerFrame frame;
    std::vector<int> box_of_measurement, box_of_bearing;
    last_boxes_.assign(obs.detections.size(), {});
    const std::vector<bool> duplicate = DuplicateBoxes(obs.detections, config_.duplicate_iou);
    for (size_t k = 0; k < obs.detections.size(); ++k) {
      const Detection& d = obs.detections[k];
      if (d.score < config_.min_detection_score) {
        last_boxes_[k].status = "below_score";
        continue;
      }
      if (duplicate[k]) {
        last_boxes_[k].status = "duplicate";
        continue;
      }
      const LocalisedTarget t = LocaliseDetection(d, obs.camera, pose, config_.localisation);
      last_boxes_[k].status = t.ok() ? "accepted" : LocalisationStatusName(t.status);
      last_boxes_[k].layered = t.layered && t.ok();
      if (t.ok()) {
        frame.measurements.push_back({t.p_world, t.depth, t.score});
        box_of_measurement.push_back(static_cast<int>(k));
      } else if (config_.bearing_updates && (t.status == LocalisationStatus::kNoDepth ||
                                             t.status == LocalisationStatus::kMixedDepth ||
                                             t.status == LocalisationStatus::kSizeMismatch)) {
        // The box is still where the fruit is: its ray keeps the track seen (target_tracker.h).
        BearingMeasurement b;
        BoxRay(d, obs.camera, pose, &b.origin, &b.direction);
        b.score = d.score;
        b.range = SizeRange(d, obs.camera, config_.localisation);
        b.range_tolerance = config_.localisation.size_tolerance;
        frame.bearings.push_back(b);
        box_of_bearing.push_back(static_cast<int>(k));
      }
    }
    if (config_.visibility_aware_misses)
      frame.visible = [&](const Eigen::Vector3d& p) {
        return ShouldSee(p, obs.camera, pose, config_.localisation);
      };
    const TrackerFed fed = tracker_.UpdateFrame(obs.camera.time, frame);
    for (size_t m = 0; m < fed.measurements.size(); ++m)
      last_boxes_[box_of_measurement[m]].track_id = fed.measurements[m];
    for (size_t b = 0; b < fed.bearings.size(); ++b) {
      last_boxes_[box_of_bearing[b]].track_id = fed.bearings[b];
      last_boxes_[box_of_bearing[b]].bearing = fed.bearings[b] >= 0;
    }
  }

  // Mission: set points for flight, arm and gripper.
  MissionInput in;
  in.time = obs.time;
  in.state = state_;
  in.imu = obs.imu;
  in.arm = obs.arm_angles;
  in.gripper = obs.gripper;
  in.tracker = &tracker_;
  // The horizontal force the flight controller spends pulling away from the fruit: mass times
  // its commanded acceleration, against the approach heading.
  const Eigen::Vector3d heading = YawRotation(mission_.plan().yaw).col(0);
  const Eigen::Vector3d force =
      last_flight_.force -
      last_flight_.force.dot(Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitZ();
  in.pull_force = -force.dot(heading);
  const MissionOutput m = mission_.Step(in);

  // Flight with the centre of mass of the arm as it is and the fruit if held.
  const MassState mass = VehicleMassState(vehicle_, obs.arm_angles, m.payload_mass);
  flight_.FreezeIntegral(m.in_contact);
  last_flight_ = flight_.Update(obs.time, obs.odometry, obs.imu, m.setpoint, mass);

  Command cmd;
  for (int i = 0; i < kNumRotors; ++i) cmd.rotor_thrust[i] = last_flight_.allocation.thrusts[i];
  cmd.arm_targets = arm_.SagCompensated(m.arm_targets, m.payload_mass);
  cmd.gripper = m.gripper;
  return cmd;
}

const RigidState& Controller::OdometryAt(double time) const {
  // The last estimate at or before `time` (frames are captured on a control tick); the oldest
  // kept when `time` is older still.
  for (auto it = odometry_history_.rbegin(); it != odometry_history_.rend(); ++it)
    if (it->first <= time + 1e-9) return it->second;
  return odometry_history_.front().second;
}

}  // namespace ffd::controller
