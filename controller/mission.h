// The picking mission as a state machine: take off, search along a scan pattern, select a fruit,
// approach it (position-based visual servoing on the tracked fruit, re-estimated every camera
// frame), reach with the arm, close the gripper on touch, pull until the stem breaks, retreat, drop
// the fruit into the bin, next fruit. Every attempt ends with an Outcome. The machine decides set
// points only; flight control and servo commands come from the Controller that owns it.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <set>
#include <vector>

#include "controller/arm_kinematics.h"
#include "controller/collision_world.h"
#include "controller/observation.h"
#include "controller/outcome.h"
#include "controller/rigid_state.h"
#include "controller/target_tracker.h"
#include "controller/trajectory.h"
#include "controller/vehicle_params.h"

namespace ffd::controller {

#define FFD_MISSION_PHASES(X) \
  X(kIdle, "idle")            \
  X(kTakeOff, "take_off")     \
  X(kSearch, "search")        \
  X(kSelect, "select")        \
  X(kApproach, "approach")    \
  X(kReach, "reach")          \
  X(kGrasp, "grasp")          \
  X(kPull, "pull")            \
  X(kRetreat, "retreat")      \
  X(kDrop, "drop")            \
  X(kDone, "done")

enum class MissionPhase {
#define FFD_PHASE_ENUM(e, name) e,
  FFD_MISSION_PHASES(FFD_PHASE_ENUM)
#undef FFD_PHASE_ENUM
};
const char* MissionPhaseName(MissionPhase phase);

struct ScanWaypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, body origin, world
  double yaw = 0;                                      // rad
};

struct MissionParams {
  double takeoff_height = 1.0;     // m, climbed from the start position
  std::vector<ScanWaypoint> scan;  // the search pattern, flown in order
  // m, world: only fruit inside it are picked (the faces being harvested); empty: anywhere.
  Eigen::AlignedBox3d work_area;
  Eigen::Vector3d bin = {0, 0, 0.5};  // m, world, the bin's opening centre
  double drop_height = 0.5;           // m, release above the bin's opening
  TrajectoryLimits limits;            // transit flights
  double servo_speed = 0.25;          // m/s, PBVS set point speed along the corridor
  double min_score = 0.5;             // tracks below this mean score are not picked
  // A track is picked only once seen in this many frames and seen lately: a handful of
  // mis-localised frames (a fruit seen through leaves) made tracks that the corridor never
  // confirmed (orchard `lost_track` in the episodes).
  int min_track_hits = 10;
  double max_unseen_to_select = 0.2;  // s
  double arrive_tolerance = 0.05;     // m, waypoint reached
  double stop_tolerance = 0.02;       // m, at the grasping stop
  // s, held at the stop, still re-detecting the fruit, before the arm reaches: the track settles
  // on close-range measurements (the nearest and most accurate) before the target is frozen.
  // The reach starts after it whether or not the fruit was seen there.
  double stop_dwell = 0.5;
  // s, the vehicle is given this long from the set point reaching the stop to settle there;
  // then the attempt ends as a timeout.
  double stop_timeout = 5.0;
  // m, set point this near the stop: the fruit may go unseen (the open fingers hide part of it)
  // without ending the attempt as lost_track; the target stays as last seen.
  double gripper_hides_within = 0.15;
  double lost_track_timeout = 1.0;          // s without re-detection once at the corridor
  double reacquire_distance = 0.08;         // m, a new track this near the target is the target
  ArmPose grasp_pose = {0.55, -0.10, 0.0};  // body frame grasp centre at the stop (fruit there)
  // m, the arm is held this short of the fruit on approach: the fingers' reach past the grasp
  // centre, the fruit's radius and 3 sigma of the target's error along the approach, so open
  // fingers stop clear of a fruit placed 3 sigma too far (at a fixed 10 cm, 1.4 cm clear of an
  // average fruit, the fingers knocked fruit off at the stop: issue 17). Sigma is the target
  // track's own along the approach, at least target_sigma; the standoff is at least
  // pre_grasp_standoff and at most max_pre_grasp_standoff.
  double pre_grasp_standoff = 0.10;
  double max_pre_grasp_standoff = 0.16;
  double finger_reach = 0.046;  // m, open fingertips past the grasp centre
  double fruit_radius = 0.04;   // m, the largest common fruit (the scene's mean plus two spreads)
  // m, the target's error along the approach at the stop, at least: the track's covariance claims
  // less, while replayed orchard episodes ended their attempts with target errors of 1.1 to 1.8 cm
  // (the judge's err_mm; controller/README.md, "Partly hidden fruit and the grasp stop").
  double target_sigma = 0.012;
  double reach_time = 1.0;  // s, arm from pre-grasp to grasp
  // m, the grasp centre stops this far short of the target along the approach. The palm sits
  // 4.4 cm behind the grasp centre and the pads reach 4.6 cm past it, so a 3.7 cm fruit centred
  // there clears the palm by 7 mm: a target 1.8 cm too deep pushed the palm into the fruit, the
  // stem pushed the vehicle back, and the pitch that caught it dropped the hand 4 cm, so the
  // pads closed under the fruit, which fell out when the stem broke (orchard seed 590100).
  // Short by this, the fruit clears the palm at errors up to 2.2 cm and still meets the pads'
  // middle at errors up to 2.5 cm the other way.
  double grasp_depth_offset = 0.015;
  // m, the reach advances only while the fruit's sideways offset from the grasp centre is under
  // this: the open pads clear an average fruit by 1.3 cm a side, and a vehicle drifted sideways
  // at the stop made a pad push the fruit off its stem (issue 17's knock-offs).
  double reach_lateral_clearance = 0.008;
  // 1/s and m: at the stop the set point moves sideways at this rate times the grasp centre's
  // sideways miss of the target, up to this far from the planned stop.
  double sideways_trim_rate = 1.5;
  double max_sideways_trim = 0.05;
  double arm_tolerance = 0.03;         // rad, arm settled
  double grasp_tolerance = 0.012;      // m, grasp centre on the fruit before closing
  double level_tolerance = 0.03;       // rad, vehicle tilt allowed when closing
  double settle_timeout = 3.0;         // s, after reach_time, to settle on the fruit
  double touch_threshold = 0.3;        // N, on each pad
  double grasp_timeout = 2.0;          // s, gripper closing
  double gripper_close_speed = 0.08;   // m/s, finger travel rate while closing (no slam)
  double squeeze_time = 0.3;           // s, both pads touching this long before pulling
  double slip_debounce = 0.1;          // s, touch lost this long while holding: slipped
  double pull_speed = 0.05;            // m/s, backing off with the fruit
  double stem_break_travel = 0.05;     // m, backed off this far still holding: stem broke
  double pull_setpoint_beyond = 0.10;  // m, how far past the break travel the set point goes
  double pull_force_rate = 10.0;       // N/s, ramp of the feedforward pull force
  double max_pull_force = 18.0;        // N, sustained pull above this aborts
  double pull_force_time = 0.5;        // s, how long above the limit before aborting
  double pull_timeout = 5.0;           // s
  double release_time = 1.0;           // s, gripper open over the bin
  double held_fruit_radius = 0.04;     // m, swept with the arm on flights between faces
  double min_via_height = 0.6;         // m, above the start: route via points no lower
  double fruit_mass = 0.2;             // kg, assumed payload once held
  double attempt_timeout = 60.0;       // s, select to drop
  // A missed grasp, a slip or a reach that did not settle backs off to the corridor's start and
  // approaches again (the fruit re-detected, the target unfrozen), this many times per attempt.
  int max_retries = 1;
  double crash_tilt = 1.2;        // rad
  double min_altitude = 0.15;     // m, above the start height less this is a crash
  double collision_accel = 40.0;  // m/s^2, specific force jump felt as an impact
};

// What the mission reads each tick.
struct MissionInput {
  double time = 0;   // s
  RigidState state;  // the controller's estimate of the vehicle
  ImuSample imu;
  ArmAngles arm{};  // rad
  GripperSensors gripper;
  const TargetTracker* tracker = nullptr;  // fruit tracks, world
  double pull_force = 0;  // N, the flight controller's force away from the fruit, horizontal
};

struct MissionOutput {
  FlatSetpoint setpoint;
  ArmAngles arm_targets{};  // rad, before sag compensation
  double gripper = 0;       // m, finger travel
  double payload_mass = 0;  // kg, held at the grasp centre
  bool in_contact = false;  // pulling against the stem: flight holds its position integral
  MissionPhase phase = MissionPhase::kIdle;
};

struct Attempt {
  int track_id = -1;                                 // -1: no target (no_detection)
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // m, world, as tracked when chosen
  double start_time = 0, end_time = 0;               // s
  Outcome outcome = Outcome::kTimeout;
};

class Mission {
 public:
  // `world` (may be null: open space) holds the scene's static structure for approach planning.
  Mission(const VehicleParams& vehicle, const MissionParams& params,
          const CollisionWorld* world = nullptr);

  MissionOutput Step(const MissionInput& input);

  MissionPhase phase() const { return phase_; }
  const std::vector<Attempt>& attempts() const { return attempts_; }
  // Fruit passed over before committing: no collision-free corridor with a line of sight to them
  // (outcome kUnreachable). They are not attempts; a scan that ends having only skipped fruit
  // records one unreachable attempt.
  const std::vector<Attempt>& skipped() const { return skipped_; }
  // Failures that were retried within an attempt (the attempt's outcome is its last try's).
  const std::vector<Attempt>& retried() const { return retried_; }
  int target_id() const { return target_id_; }
  const Eigen::Vector3d& target() const { return target_; }  // m, world, as last tracked
  bool attempt_open() const { return attempt_open_; }        // an attempt under way
  double attempt_start() const { return attempt_start_; }    // s, of the one under way
  const ApproachPlan& plan() const { return plan_; }

 private:
  void Enter(MissionPhase phase, double t);
  // Straight to p at heading yaw (the approach corridor, backing out of it).
  void FlyTo(const Eigen::Vector3d& p, double yaw, const MissionInput& in);
  // To p by the route ChooseRoute picks (flights between faces, to the bin and back), its legs
  // flown one after the other; Arrived tells when the last has.
  void FlyRoute(const Eigen::Vector3d& p, double yaw, const MissionInput& in);
  void StartSegment(const Eigen::Vector3d& p, double yaw, const MissionInput& in);
  void EndAttempt(Outcome outcome, double t);
  // Ends the attempt and retreats empty, or, for a retryable failure with retries left, backs off
  // to the corridor's start to approach the same fruit again.
  void Abort(Outcome outcome, const MissionInput& in);
  void ResumeSearch(const MissionInput& in);
  bool SegmentArrived(const MissionInput& in) const;
  bool Arrived(const MissionInput& in) const;  // the flight's last leg, route or straight
  ArmAngles ArmFor(const ArmPose& pose) const;
  // The arm's targets holding the grasp centre standoff_ short of the grasp pose.
  ArmAngles PreGraspAngles() const;  // IK, or the last good targets when infeasible
  bool SelectTarget(const MissionInput& in);
  // Confident, seen often and lately, untried, inside the work area.
  bool Pickable(const Track& track, double t) const;
  // The target's track: by id, else a confirmed track within reacquire_distance of the last known
  // position (the fruit left the view in transit, and its old track was deleted); may be null.
  const Track* FindTarget(const MissionInput& in);
  Eigen::Vector3d StopFor(const Eigen::Vector3d& fruit) const;
  // The pre-grasp standoff for a target tracked as `track`, approached at heading `yaw`.
  double StandoffFor(const Track& track, double yaw) const;
  Eigen::Vector3d GraspCentreWorld(const MissionInput& in) const;  // m, from odometry + encoders
  // Arm targets putting the grasp centre a fraction `s` of the way from pre-grasp onto its grasp
  // point, grasp_depth_offset short of the target as last seen on approach (that point, in the
  // heading frame now, returned in `aim`); false when IK fails.
  bool ServoArmOntoFruit(const MissionInput& in, double s, Eigen::Vector3d* aim);
  // The target as last seen on approach, from the body origin, in the heading frame (yaw only).
  Eigen::Vector3d TargetInHeadingFrame(const MissionInput& in) const;
  MissionOutput Output(const MissionInput& in) const;
  // The checks that end an attempt whatever the phase (crash, collision, timeout, slip); true
  // when one did.
  bool Aborted(const MissionInput& in);
  // One method per phase, called by Step after the checks above.
  void TakeOff(const MissionInput& in);
  void Search(const MissionInput& in);
  void Approach(const MissionInput& in, double dt);
  void Reach(const MissionInput& in, double dt);
  // Moves the servo set point toward the stop (plus the sideways trim) at the servo speed; once
  // there, trims the sideways miss and returns true.
  bool ServoTowardStop(const MissionInput& in, double dt);
  void Grasp(const MissionInput& in, double dt);
  void Pull(const MissionInput& in, double dt);
  void Retreat(const MissionInput& in);
  void Drop(const MissionInput& in);
  // `*since` is the time `condition` has held since: set at its first tick, cleared when it fails.
  static void UpdateSince(bool condition, double t, std::optional<double>* since);
  // Whether the vehicle, arm out holding a fruit, flies from -> to while turning from yaw_from to
  // yaw_to (as a segment does, both by the same fraction) clear of the known structure and the
  // foliage (always, without a collision world).
  bool LegFree(const Eigen::Vector3d& from, double yaw_from, const Eigen::Vector3d& to,
               double yaw_to) const;
  // The points a flight from -> to passes, ending with `to`: straight when that leg is free, else
  // the shortest free route by one or two via points, backed away from the faces at either end
  // (against the headings) and raised; straight as before when none is free. The turn is flown on
  // the first leg.
  std::vector<Eigen::Vector3d> ChooseRoute(const Eigen::Vector3d& from, double from_yaw,
                                           const Eigen::Vector3d& to, double to_yaw) const;

  VehicleParams vehicle_;
  MissionParams params_;
  const CollisionWorld* world_;
  ArmKinematics arm_;

  MissionPhase phase_ = MissionPhase::kIdle;
  double phase_start_ = 0;
  std::optional<double> last_time_;
  MinimumJerkSegment segment_;
  FlatSetpoint servo_;  // PBVS set point (approach, pull)
  bool servoing_ = false;
  int next_waypoint_ = 0;
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();

  int target_id_ = -1;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  std::optional<double> unseen_since_;  // s, target not seen since (at or in the corridor)
  ApproachPlan plan_;
  std::set<int> tried_;
  std::vector<Attempt> attempts_;
  std::vector<Attempt> skipped_;
  std::vector<Attempt> retried_;
  int retries_ = 0;                          // of the attempt under way
  bool retry_pending_ = false;               // backing off to approach again
  std::optional<double> at_stop_since_;      // s, set point at the stop since (approach)
  std::optional<double> set_at_stop_since_;  // s, the set point reached the stop (approach)
  bool attempt_open_ = false;
  double attempt_start_ = 0;

  ArmAngles arm_targets_{};
  ArmAngles pre_grasp_angles_{};  // the arm at standoff_ short of the grasp pose (PreGraspAngles)
  double standoff_ = 0;           // m, this attempt's pre-grasp standoff (StandoffFor)
  double reach_progress_ = 0;     // of the reach's stroke, 0 to 1 (Reach)
  Eigen::Vector3d sideways_trim_ = Eigen::Vector3d::Zero();  // m, world (ServoTowardStop)
  double gripper_ = 0;
  bool holding_ = false;
  Eigen::Vector3d pull_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pull_start_grasp_ = Eigen::Vector3d::Zero();
  std::optional<double> pull_over_since_;  // s, pulling over the force limit since
  std::optional<double> touch_since_;      // s, both pads touching since (grasp)
  std::optional<double> untouched_since_;  // s, touch lost since (holding)
  bool retreat_with_fruit_ = false;
  std::vector<Eigen::Vector3d> route_;  // the route's points still to fly to after this segment
  double route_yaw_ = 0;                // rad, their heading
  bool released_ = false;
};

}  // namespace ffd::controller
