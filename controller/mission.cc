#include "controller/mission.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "controller/flight_controller.h"

namespace ffd::controller {
namespace {

constexpr const char* kPhaseNames[] = {
#define FFD_PHASE_NAME(e, name) name,
    FFD_MISSION_PHASES(FFD_PHASE_NAME)
#undef FFD_PHASE_NAME
};

// rad, between the body's z axis and the world's.
double Tilt(const RigidState& state) {
  return std::acos(std::clamp(state.orientation.toRotationMatrix()(2, 2), -1.0, 1.0));
}

bool Touching(const GripperSensors& g, double threshold) {
  return g.touch_left > threshold && g.touch_right > threshold;
}

}  // namespace

const char* MissionPhaseName(MissionPhase phase) {
  const int i = static_cast<int>(phase);
  return i >= 0 && i < static_cast<int>(sizeof(kPhaseNames) / sizeof(kPhaseNames[0]))
             ? kPhaseNames[i]
             : "unknown";
}

Mission::Mission(const VehicleParams& vehicle, const MissionParams& params,
                 const CollisionWorld* world)
    : vehicle_(vehicle), params_(params), world_(world), arm_(vehicle) {
  arm_targets_ = vehicle_.home_arm;
  standoff_ = params_.pre_grasp_standoff;
  pre_grasp_angles_ = PreGraspAngles();
}

ArmAngles Mission::PreGraspAngles() const {
  return ArmFor(PlanGraspPoses({params_.grasp_pose.x, params_.grasp_pose.z},
                               params_.grasp_pose.pitch, standoff_, 0)
                    .pre_grasp);
}

double Mission::StandoffFor(const Track& track, double yaw) const {
  const Eigen::Vector3d heading = YawRotation(yaw).col(0);
  const double sigma = std::max(params_.target_sigma,
                                std::sqrt(std::max(0.0, heading.dot(track.covariance * heading))));
  return std::clamp(params_.finger_reach + params_.fruit_radius + 3 * sigma,
                    params_.pre_grasp_standoff,
                    std::max(params_.pre_grasp_standoff, params_.max_pre_grasp_standoff));
}

void Mission::Enter(MissionPhase phase, double t) {
  phase_ = phase;
  phase_start_ = t;
}

void Mission::FlyTo(const Eigen::Vector3d& p, double yaw, const MissionInput& in) {
  route_.clear();
  StartSegment(p, yaw, in);
}

void Mission::FlyRoute(const Eigen::Vector3d& p, double yaw, const MissionInput& in) {
  const FlatSetpoint from = Output(in).setpoint;
  route_ = ChooseRoute(from.position, from.yaw, p, yaw);
  route_yaw_ = yaw;
  const Eigen::Vector3d first = route_.front();
  route_.erase(route_.begin());
  StartSegment(first, yaw, in);
}

void Mission::StartSegment(const Eigen::Vector3d& p, double yaw, const MissionInput& in) {
  // From the current set point when there is one (no jump), else from where we are.
  const FlatSetpoint from = Output(in).setpoint;
  const bool have = phase_ != MissionPhase::kIdle;
  segment_ = MinimumJerkSegment(have ? from.position : in.state.position,
                                have ? from.velocity : Eigen::Vector3d::Zero(),
                                have ? from.yaw : YawOf(in.state.orientation.toRotationMatrix()), p,
                                yaw, in.time, params_.limits);
  servoing_ = false;
}

bool Mission::SegmentArrived(const MissionInput& in) const {
  return segment_.Done(in.time) &&
         (in.state.position - segment_.goal()).norm() < params_.arrive_tolerance;
}

bool Mission::Arrived(const MissionInput& in) const { return route_.empty() && SegmentArrived(in); }

ArmAngles Mission::ArmFor(const ArmPose& pose) const {
  const IkResult ik = arm_.Inverse(pose, arm_targets_);
  return ik.ok() ? ik.angles : arm_targets_;
}

const Track* Mission::FindTarget(const MissionInput& in) {
  if (!in.tracker) return nullptr;
  if (const Track* track = in.tracker->Find(target_id_)) return track;
  const Track* best = nullptr;
  double best_d = params_.reacquire_distance;
  for (const Track* track : in.tracker->Confirmed()) {
    const double d = (track->position - target_).norm();
    if (d < best_d) {
      best_d = d;
      best = track;
    }
  }
  if (best) target_id_ = best->id;
  return best;
}

bool Mission::ServoArmOntoFruit(const MissionInput& in, double s, Eigen::Vector3d* aim) {
  // The target stays where the approach last saw it: from here on the gripper hides the fruit
  // from the camera, and boxes of a half-hidden fruit moved the estimate by 2-5 cm (MuJoCo
  // episodes). The arm still follows the vehicle's own motion through the odometry.
  // In the heading frame (yaw only), not the body frame: an arm that chased the body's pitch
  // would push the body further with its reaction torque (a loop that oscillates at ~3 Hz).
  const Eigen::Vector3d p = TargetInHeadingFrame(in);
  const GraspPoses poses = PlanGraspPoses({p.x(), p.z()}, params_.grasp_pose.pitch, standoff_, 0,
                                          params_.grasp_depth_offset);
  if (aim) *aim = {poses.grasp.x, p.y(), poses.grasp.z};
  ArmPose pose = poses.pre_grasp;
  pose.x += s * (poses.grasp.x - pose.x);
  pose.z += s * (poses.grasp.z - pose.z);
  const IkResult ik = arm_.Inverse(pose, arm_targets_);
  if (ik.ok()) arm_targets_ = ik.angles;
  return ik.ok();
}

Eigen::Vector3d Mission::TargetInHeadingFrame(const MissionInput& in) const {
  return YawRotation(YawOf(in.state.orientation.toRotationMatrix())).transpose() *
         (target_ - in.state.position);
}

Eigen::Vector3d Mission::GraspCentreWorld(const MissionInput& in) const {
  const ArmPose p = arm_.Forward(in.arm);
  return in.state.position + in.state.orientation * Eigen::Vector3d(p.x, 0, p.z);
}

Eigen::Vector3d Mission::StopFor(const Eigen::Vector3d& fruit) const {
  return fruit -
         YawRotation(plan_.yaw) * Eigen::Vector3d(params_.grasp_pose.x, 0, params_.grasp_pose.z);
}

bool Mission::LegFree(const Eigen::Vector3d& from, double yaw_from, const Eigen::Vector3d& to,
                      double yaw_to) const {
  if (!world_) return true;
  ApproachQuery query;  // the arm at its grasp pose, the held fruit at its end
  query.fruit_in_body = {params_.grasp_pose.x, 0, params_.grasp_pose.z};
  query.shoulder_in_body = vehicle_.shoulder_position;
  query.arm_clear_of_fruit = -params_.held_fruit_radius;
  // In pieces of at most 22.5 degrees of turn, each swept at the headings of both its ends.
  const double turn = std::remainder(yaw_to - yaw_from, 2 * M_PI);
  const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / (M_PI / 8))));
  for (int k = 0; k < pieces; ++k) {
    const double s0 = static_cast<double>(k) / pieces, s1 = static_cast<double>(k + 1) / pieces;
    const Eigen::Vector3d a = from + s0 * (to - from), b = from + s1 * (to - from);
    for (const double s : {s0, s1}) {
      if (world_
              ->SweepVehicle(VehicleEnvelope{}, query, yaw_from + s * turn, a, b,
                             Obstacles::kStructureAndFoliage)
              .hit)
        return false;
    }
  }
  return true;
}

std::vector<Eigen::Vector3d> Mission::ChooseRoute(const Eigen::Vector3d& from, double from_yaw,
                                                  const Eigen::Vector3d& to, double to_yaw) const {
  if (LegFree(from, from_yaw, to, to_yaw)) return {to};
  // Candidates, shortest first: out of the face left or the face ahead, and up or down (one via
  // point), or both at one height (out, across, in: two; a flight across a row goes over it).
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d back_from = -YawRotation(from_yaw).col(0),
                        back_to = -YawRotation(to_yaw).col(0);
  std::vector<std::pair<double, std::vector<Eigen::Vector3d>>> routes;
  auto add = [&](std::vector<Eigen::Vector3d> points) {
    double length = 0;
    Eigen::Vector3d at = from;
    for (const Eigen::Vector3d& p : points) {
      if (p.z() < home_.z() + params_.min_via_height) return;
      length += (p - at).norm();
      at = p;
    }
    points.push_back(to);
    routes.emplace_back(length + (to - at).norm(), std::move(points));
  };
  for (const double a : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    const Eigen::Vector3d out = from + a * back_from, in = to + a * back_to;
    for (const double h : {-0.4, 0.0, 0.4, 0.8, 1.2, 1.6}) {
      if (a == 0 && h == 0) continue;
      add({out + h * up});
      add({in + h * up});
    }
    // Out and in at one height: over a row between the faces.
    const double top = std::max(from.z(), to.z());
    for (const double h : {0.0, 0.4, 0.8, 1.2, 1.6, 2.0}) {
      add({{out.x(), out.y(), top + h}, {in.x(), in.y(), top + h}});
    }
  }
  std::stable_sort(routes.begin(), routes.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [length, points] : routes) {
    bool free = LegFree(from, from_yaw, points[0], to_yaw);
    for (size_t i = 1; free && i < points.size(); ++i)
      free = LegFree(points[i - 1], to_yaw, points[i], to_yaw);
    if (free) return points;
  }
  return {to};  // none found: straight there, as before
}

void Mission::EndAttempt(Outcome outcome, double t) {
  if (!attempt_open_) return;
  attempts_.push_back({target_id_, target_, attempt_start_, t, outcome});
  attempt_open_ = false;
}

void Mission::Abort(Outcome outcome, const MissionInput& in) {
  // Retried: a grasp that missed, slipped off a fruit still on its stem, or did not settle (the
  // fruit is still there, the estimate was off). Not retried: a lost track (nothing to go back
  // for), a slip after the stem broke (the fruit has fallen: a retry ended as lost_track, orchard
  // seed 698193), a collision, a stem that held, the attempt's own timeout.
  const bool fruit_on_stem = !retreat_with_fruit_;
  const bool retryable = outcome == Outcome::kMissedGrasp ||
                         (outcome == Outcome::kSlipped && fruit_on_stem) ||
                         (outcome == Outcome::kTimeout && phase_ == MissionPhase::kReach);
  retry_pending_ = attempt_open_ && retryable && retries_ < params_.max_retries;
  if (retry_pending_) {
    ++retries_;
    retried_.push_back({target_id_, target_, attempt_start_, in.time, outcome});
    arm_targets_ = pre_grasp_angles_;
  } else {
    EndAttempt(outcome, in.time);
  }
  gripper_ = 0;
  holding_ = false;
  retreat_with_fruit_ = false;
  Enter(MissionPhase::kRetreat, in.time);
  // Out of the corridor straight; from a flight between faces (to the bin) by a route.
  if (servoing_) {
    FlyTo(plan_.start, plan_.yaw, in);
  } else {
    FlyRoute(plan_.start, plan_.yaw, in);
  }
}

void Mission::ResumeSearch(const MissionInput& in) {
  arm_targets_ = vehicle_.home_arm;
  gripper_ = 0;
  Enter(MissionPhase::kSearch, in.time);
  const int i = std::min<int>(next_waypoint_, static_cast<int>(params_.scan.size()) - 1);
  if (i >= 0) FlyRoute(params_.scan[i].position, params_.scan[i].yaw, in);
}

bool Mission::Pickable(const Track& track, double t) const {
  // A fruit passed over stays passed over when its track is re-created (it left the view).
  for (const Attempt& s : skipped_) {
    if ((s.target - track.position).norm() < params_.reacquire_distance) return false;
  }
  return track.score >= params_.min_score && track.hits >= params_.min_track_hits &&
         t - track.last_seen <= params_.max_unseen_to_select && !tried_.count(track.id) &&
         (params_.work_area.isEmpty() || params_.work_area.contains(track.position));
}

bool Mission::SelectTarget(const MissionInput& in) {
  if (!in.tracker) return false;
  std::vector<const Track*> candidates;
  for (const Track* track : in.tracker->Confirmed()) {
    if (Pickable(*track, in.time)) candidates.push_back(track);
  }
  // Confident first, then near.
  std::sort(candidates.begin(), candidates.end(), [&](const Track* a, const Track* b) {
    const double da = (a->position - in.state.position).norm(),
                 db = (b->position - in.state.position).norm();
    return a->score - 0.1 * da > b->score - 0.1 * db;
  });
  for (const Track* track : candidates) {
    tried_.insert(track->id);
    const Eigen::Vector3d d = track->position - in.state.position;
    ApproachQuery query;
    query.fruit = track->position;
    query.fruit_in_body = {params_.grasp_pose.x, 0, params_.grasp_pose.z};
    query.shoulder_in_body = vehicle_.shoulder_position;
    query.camera_in_body = vehicle_.T_body_camera.translation();
    query.preferred_yaw = std::atan2(d.y(), d.x());
    ApproachPlan plan;
    if (world_) {
      plan = world_->ChooseApproach(query, VehicleEnvelope{});
    } else {
      plan.status = ApproachStatus::kFound;
      plan.yaw = query.preferred_yaw;
      const Eigen::Matrix3d R = YawRotation(plan.yaw);
      plan.stop = query.fruit - R * query.fruit_in_body;
      plan.start = plan.stop - query.corridor_length * R.col(0);
    }
    if (plan.status != ApproachStatus::kFound || !arm_.Inverse(params_.grasp_pose, {}).ok()) {
      // Passed over before committing: the next candidate may be reachable.
      skipped_.push_back({track->id, track->position, in.time, in.time, Outcome::kUnreachable});
      continue;
    }
    target_id_ = track->id;
    target_ = track->position;
    plan_ = plan;
    standoff_ = StandoffFor(*track, plan_.yaw);
    sideways_trim_.setZero();
    pre_grasp_angles_ = PreGraspAngles();
    unseen_since_.reset();
    at_stop_since_.reset();
    set_at_stop_since_.reset();
    retries_ = 0;
    retry_pending_ = false;
    attempt_open_ = true;
    attempt_start_ = in.time;
    Enter(MissionPhase::kApproach, in.time);
    FlyRoute(plan_.start, plan_.yaw, in);
    arm_targets_ = pre_grasp_angles_;
    return true;
  }
  return false;
}

MissionOutput Mission::Output(const MissionInput& in) const {
  MissionOutput out;
  out.setpoint = servoing_ ? servo_ : segment_.Sample(in.time);
  out.arm_targets = arm_targets_;
  out.gripper = gripper_;
  out.payload_mass = holding_ ? params_.fruit_mass : 0;
  out.in_contact = phase_ == MissionPhase::kPull;
  out.phase = phase_;
  return out;
}

void Mission::UpdateSince(bool condition, double t, std::optional<double>* since) {
  if (!condition) {
    since->reset();
  } else if (!*since) {
    *since = t;
  }
}

MissionOutput Mission::Step(const MissionInput& in) {
  const double dt = last_time_ ? std::max(0.0, in.time - *last_time_) : 0;
  last_time_ = in.time;
  if (phase_ == MissionPhase::kIdle) {
    home_ = in.state.position;
    FlyTo(home_ + Eigen::Vector3d(0, 0, params_.takeoff_height),
          YawOf(in.state.orientation.toRotationMatrix()), in);
    Enter(MissionPhase::kTakeOff, in.time);
    return Output(in);
  }
  if (phase_ == MissionPhase::kDone || Aborted(in)) return Output(in);
  if (!route_.empty() && SegmentArrived(in)) {  // on to the route's next point
    const Eigen::Vector3d next = route_.front();
    route_.erase(route_.begin());
    StartSegment(next, route_yaw_, in);
  }
  switch (phase_) {
    case MissionPhase::kTakeOff:
      TakeOff(in);
      break;
    case MissionPhase::kSelect:
      // One tick: choose among the confirmed fruit, or back to the scan where it left off.
      if (!SelectTarget(in)) Enter(MissionPhase::kSearch, in.time);
      break;
    case MissionPhase::kSearch:
      Search(in);
      break;
    case MissionPhase::kApproach:
      Approach(in, dt);
      break;
    case MissionPhase::kReach:
      Reach(in, dt);
      break;
    case MissionPhase::kGrasp:
      Grasp(in, dt);
      break;
    case MissionPhase::kPull:
      Pull(in, dt);
      break;
    case MissionPhase::kRetreat:
      Retreat(in);
      break;
    case MissionPhase::kDrop:
      Drop(in);
      break;
    case MissionPhase::kIdle:
    case MissionPhase::kDone:
      break;
  }
  return Output(in);
}

bool Mission::Aborted(const MissionInput& in) {
  if (Tilt(in.state) > params_.crash_tilt ||
      in.state.position.z() < home_.z() - params_.min_altitude) {
    if (!attempt_open_)
      attempts_.push_back({-1, in.state.position, in.time, in.time, Outcome::kCrash});
    EndAttempt(Outcome::kCrash, in.time);
    Enter(MissionPhase::kDone, in.time);
    return true;
  }
  if (attempt_open_ && in.imu.accel.norm() > params_.collision_accel) {
    Abort(Outcome::kCollision, in);
    return true;
  }
  if (attempt_open_ && in.time - attempt_start_ > params_.attempt_timeout) {
    Abort(Outcome::kTimeout, in);
    return true;
  }
  const bool touching = Touching(in.gripper, params_.touch_threshold);
  UpdateSince(holding_ && !touching && !released_, in.time, &untouched_since_);
  if (untouched_since_ && in.time - *untouched_since_ > params_.slip_debounce) {
    Abort(Outcome::kSlipped, in);
    return true;
  }
  return false;
}

void Mission::TakeOff(const MissionInput& in) {
  if (!Arrived(in)) return;
  next_waypoint_ = 0;
  if (params_.scan.empty()) {
    attempts_.push_back({-1, in.state.position, in.time, in.time, Outcome::kNoDetection});
    Enter(MissionPhase::kDone, in.time);
  } else {
    ResumeSearch(in);
  }
}

void Mission::Search(const MissionInput& in) {
  if (in.tracker) {
    for (const Track* track : in.tracker->Confirmed()) {
      if (Pickable(*track, in.time)) {
        Enter(MissionPhase::kSelect, in.time);
        return;
      }
    }
  }
  if (!Arrived(in)) return;
  ++next_waypoint_;
  if (next_waypoint_ < static_cast<int>(params_.scan.size())) {
    FlyRoute(params_.scan[next_waypoint_].position, params_.scan[next_waypoint_].yaw, in);
    return;
  }
  if (attempts_.empty() && !skipped_.empty()) {
    attempts_.push_back(skipped_.front());  // fruit were found, and none could be reached
  } else if (attempts_.empty()) {
    attempts_.push_back({-1, in.state.position, in.time, in.time, Outcome::kNoDetection});
  }
  Enter(MissionPhase::kDone, in.time);
}

void Mission::Approach(const MissionInput& in, double dt) {
  // In transit to the corridor the fruit may leave the view (the vehicle turns to the approach
  // heading); from the corridor on it must be seen again within the timeout.
  const Track* track = FindTarget(in);
  const bool seen = track && in.time - track->last_seen <= params_.lost_track_timeout;
  const bool in_transit = !servoing_ && !Arrived(in);
  // In the corridor's last stretch the open fingers hide part of the fruit and its boxes are
  // refused (flat, or depths mixed with the fingers'): the target is then kept as last seen.
  const bool hidden_by_gripper =
      servoing_ && (StopFor(target_) - servo_.position).norm() < params_.gripper_hides_within;
  if (seen) {
    target_ = track->position;  // re-detected every frame: the servo follows it
    unseen_since_.reset();
  } else if (!in_transit && !hidden_by_gripper) {
    if (!unseen_since_) unseen_since_ = in.time;
    if (in.time - *unseen_since_ > params_.lost_track_timeout) {
      Abort(Outcome::kLostTrack, in);
      return;
    }
  }
  if (!servoing_ && Arrived(in)) {
    servo_ = segment_.Sample(in.time);
    servoing_ = true;
  }
  if (!servoing_) return;
  if (!ServoTowardStop(in, dt)) return;
  // Held off the stop (pressed against a branch the plan did not know): on to the next fruit,
  // where waiting out the attempt's timeout spent a minute of the episode.
  if (!set_at_stop_since_) set_at_stop_since_ = in.time;
  if (in.time - *set_at_stop_since_ > params_.stop_timeout) {
    Abort(Outcome::kTimeout, in);
    return;
  }
  // At the stop: dwell there while the close-range detections refine the target.
  UpdateSince((in.state.position - servo_.position).norm() < params_.stop_tolerance, in.time,
              &at_stop_since_);
  if (at_stop_since_ && in.time - *at_stop_since_ >= params_.stop_dwell) {
    at_stop_since_.reset();
    set_at_stop_since_.reset();
    reach_progress_ = 0;
    Enter(MissionPhase::kReach, in.time);
  }
}

bool Mission::ServoTowardStop(const MissionInput& in, double dt) {
  const Eigen::Vector3d to_stop = StopFor(target_) + sideways_trim_ - servo_.position;
  const double step = params_.servo_speed * dt;
  servo_.velocity.setZero();
  if (to_stop.norm() > step) {
    servo_.velocity = params_.servo_speed * to_stop.normalized();
    servo_.position += step * to_stop.normalized();
    return false;
  }
  servo_.position += to_stop;
  // At the stop the grasp centre's sideways miss (a degree of yaw error is 1 cm at the grasp
  // centre, and the position loop holds a centimetre's offset) is trimmed out of the set point.
  // Only while the vehicle keeps to its set point: one held back (by a branch) would wind the
  // trim up without moving.
  const Eigen::Vector3d side = YawRotation(YawOf(in.state.orientation.toRotationMatrix())).col(1);
  if ((in.state.position - servo_.position).norm() < params_.stop_tolerance)
    sideways_trim_ += params_.sideways_trim_rate * dt * TargetInHeadingFrame(in).y() * side;
  if (sideways_trim_.norm() > params_.max_sideways_trim)
    sideways_trim_ *= params_.max_sideways_trim / sideways_trim_.norm();
  return true;
}

void Mission::Reach(const MissionInput& in, double dt) {
  // The arm slides from pre-grasp onto the fruit as seen now (PBVS for the arm), pausing while
  // the vehicle is sideways of it (the trimmed set point brings it back).
  ServoTowardStop(in, dt);
  if (std::abs(TargetInHeadingFrame(in).y()) < params_.reach_lateral_clearance)
    reach_progress_ = std::min(1.0, reach_progress_ + dt / params_.reach_time);
  const double u = reach_progress_;
  const double s = u * u * u * (10 - 15 * u + 6 * u * u);  // minimum jerk: no servo kick
  Eigen::Vector3d aim;
  if (!ServoArmOntoFruit(in, s, &aim)) {
    Abort(Outcome::kUnreachable, in);
    return;
  }
  // Settled: the arm at its targets and the grasp centre (by the encoders) at its grasp point.
  const ArmPose reached = arm_.Forward(in.arm);
  bool settled = s >= 1 && Tilt(in.state) < params_.level_tolerance &&
                 std::hypot(reached.x - aim.x(), reached.z - aim.z()) < params_.grasp_tolerance &&
                 std::abs(aim.y()) < params_.grasp_tolerance;
  for (int i = 0; i < kNumArmJoints; ++i) {
    settled = settled && std::abs(in.arm[i] - arm_targets_[i]) < params_.arm_tolerance;
  }
  if (settled) {
    Enter(MissionPhase::kGrasp, in.time);
  } else if (in.time - phase_start_ > params_.reach_time + params_.settle_timeout) {
    Abort(Outcome::kTimeout, in);
  }
}

void Mission::Grasp(const MissionInput& in, double dt) {
  // Close at a bounded speed; on touch, squeeze (the actuator's force limit sets the grip).
  gripper_ = std::min(vehicle_.gripper_closed_travel, std::max(gripper_, in.gripper.finger_travel) +
                                                          params_.gripper_close_speed * dt);
  const bool touching = Touching(in.gripper, params_.touch_threshold);
  UpdateSince(touching, in.time, &touch_since_);
  if (touching) {
    gripper_ = vehicle_.gripper_closed_travel;
  } else if (in.gripper.touch_left <= params_.touch_threshold &&
             in.gripper.touch_right <= params_.touch_threshold) {
    // Until the pads touch, the arm keeps following the fruit through the vehicle's motion.
    ServoArmOntoFruit(in, 1.0, nullptr);
  }
  if (touch_since_ && in.time - *touch_since_ >= params_.squeeze_time) {
    touch_since_.reset();
    holding_ = true;
    released_ = false;
    pull_start_ = in.state.position;
    pull_start_grasp_ = GraspCentreWorld(in);
    pull_over_since_.reset();
    Enter(MissionPhase::kPull, in.time);
  } else if ((!touch_since_ && in.gripper.finger_travel > 0.95 * vehicle_.gripper_closed_travel) ||
             in.time - phase_start_ > params_.grasp_timeout) {
    Abort(Outcome::kMissedGrasp, in);
  }
}

void Mission::Pull(const MissionInput& in, double dt) {
  const Eigen::Vector3d heading = YawRotation(plan_.yaw).col(0);
  // The stem has broken once the grasp centre (odometry and encoders), still touching the fruit,
  // has come away from where it closed.
  const double backed = (pull_start_grasp_ - GraspCentreWorld(in)).dot(heading);
  if (backed >= params_.stem_break_travel) {
    // Free of the stem: retreat from where the vehicle is, not from the pulled set point (which
    // lies well behind it), so the vehicle does not lurch with the fruit.
    servo_.position = in.state.position;
    servo_.velocity = in.state.velocity;
    servo_.acceleration.setZero();
    retreat_with_fruit_ = true;
    Enter(MissionPhase::kRetreat, in.time);
    FlyTo(plan_.start, plan_.yaw, in);
    return;
  }
  UpdateSince(in.pull_force > params_.max_pull_force, in.time, &pull_over_since_);
  if ((pull_over_since_ && in.time - *pull_over_since_ > params_.pull_force_time) ||
      in.time - phase_start_ > params_.pull_timeout) {
    Abort(Outcome::kStemNotBroken, in);
    return;
  }
  // Back off along the approach at the pull speed: the growing position error is the pull.
  const double limit = params_.stem_break_travel + params_.pull_setpoint_beyond;
  if ((pull_start_ - servo_.position).dot(heading) < limit) {
    servo_.position -= params_.pull_speed * dt * heading;
    servo_.velocity = -params_.pull_speed * heading;
  } else {
    servo_.velocity.setZero();
  }
  // Pull force feedforward, ramped: the stem holds the vehicle back, so the position error alone
  // would pull only as hard as the position gain allows.
  const double pull =
      std::min(params_.max_pull_force, params_.pull_force_rate * (in.time - phase_start_));
  servo_.acceleration = -pull / (vehicle_.mass + params_.fruit_mass) * heading;
  servoing_ = true;
}

void Mission::Retreat(const MissionInput& in) {
  if (!Arrived(in)) return;
  if (retry_pending_) {
    // Again from the corridor's start: the servo takes over from here and follows the fruit as
    // it is re-detected.
    retry_pending_ = false;
    unseen_since_.reset();
    at_stop_since_.reset();
    set_at_stop_since_.reset();
    sideways_trim_.setZero();
    Enter(MissionPhase::kApproach, in.time);
  } else if (retreat_with_fruit_) {
    // Grasp centre (the fruit) over the bin's opening, by a route clear of the known structure
    // and the foliage.
    const Eigen::Vector3d above = params_.bin + Eigen::Vector3d(0, 0, params_.drop_height);
    const Eigen::Vector3d drop_goal =
        above -
        YawRotation(plan_.yaw) * Eigen::Vector3d(params_.grasp_pose.x, 0, params_.grasp_pose.z);
    Enter(MissionPhase::kDrop, in.time);
    FlyRoute(drop_goal, plan_.yaw, in);
  } else {
    ResumeSearch(in);
  }
}

void Mission::Drop(const MissionInput& in) {
  if (!released_ && Arrived(in)) {
    released_ = true;
    gripper_ = 0;
    phase_start_ = in.time;
  }
  if (released_ && in.time - phase_start_ > params_.release_time) {
    holding_ = false;
    released_ = false;
    retreat_with_fruit_ = false;
    EndAttempt(Outcome::kSuccess, in.time);
    ResumeSearch(in);
  }
}

}  // namespace ffd::controller
