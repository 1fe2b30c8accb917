// A Bullet collision world (btCollisionWorld) of the scene's static structure, for the questions
// the mission asks before it commits to a fruit: is there a line of sight to it (ray tests), and
// from which direction can the vehicle with its outstretched arm fly in and stop at grasping
// distance without touching anything (convex sweep tests along the approach corridor)?
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "controller/static_obstacle.h"

namespace ffd::controller {

// The vehicle's bounding shapes for planning, in the body frame.
struct VehicleEnvelope {
  Eigen::Vector3d body_half_extents = {0.32, 0.32, 0.15};  // m, rotors, plate and skids
  Eigen::Vector3d body_centre = {0, 0, -0.1};              // m, of that box
  double arm_radius = 0.06;                                // m, arm capsule incl. open fingers
  double margin = 0.05;                                    // m, added clearance
};

struct RayHit {
  bool hit = false;
  double fraction = 1;  // along from -> to
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int obstacle_id = -1;
};

struct SweepHit {
  bool hit = false;
  double fraction = 1;  // of the motion free before the first contact (0: blocked at the start)
  int obstacle_id = -1;
};

enum class ApproachStatus {
  kFound,
  kBlocked,        // every candidate direction's corridor collides
  kNoLineOfSight,  // some corridors are free, but from none of them can the camera see the fruit
};
const char* ApproachStatusName(ApproachStatus status);

struct ApproachQuery {
  Eigen::Vector3d fruit = Eigen::Vector3d::Zero();  // m, world
  // Body-frame position of the fruit when the vehicle is at its grasping stop (from the arm's
  // grasp pose: the fruit sits at the grasp centre).
  Eigen::Vector3d fruit_in_body = {0.55, 0, -0.1};
  Eigen::Vector3d shoulder_in_body = {0.02, 0, -0.055};  // m, where the arm capsule starts
  Eigen::Vector3d camera_in_body = {0.126, 0, 0.012};    // m, for the line-of-sight ray
  double corridor_length = 1.0;                          // m, straight flight in before the stop
  double arm_clear_of_fruit = 0.08;  // m, the arm capsule ends this short of the fruit centre
  double fruit_radius = 0.04;        // m, ray hits this close to the fruit do not block the view
  double preferred_yaw = 0;          // rad, heading to prefer (e.g. facing from where we are)
  int num_headings = 16;             // candidate headings, evenly spaced
};

struct ApproachPlan {
  ApproachStatus status = ApproachStatus::kBlocked;
  double yaw = 0;                                   // rad, vehicle heading for the approach
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // m, body origin where the corridor starts
  Eigen::Vector3d stop = Eigen::Vector3d::Zero();   // m, body origin at grasping distance
  int free_headings = 0;                            // how many candidates were clear
};

// Which obstacles a query sees: the structure only (corridors into a crown, sight lines through
// its gaps), or the foliage as well (flights between faces).
enum class Obstacles { kStructure, kStructureAndFoliage };

class CollisionWorld {
 public:
  explicit CollisionWorld(const std::vector<StaticObstacle>& obstacles);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // First hit of the segment from -> to (m, world), of the structure.
  RayHit Ray(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  // True when nothing lies between the two points, ignoring hits within `ignore_near_target` (m)
  // of `to` (the fruit's own surroundings).
  bool LineOfSight(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                   double ignore_near_target = 0) const;

  // Sweeps a box (half extents, m) or a capsule (radius, from a to b in its own frame along z) from
  // pose `from` to pose `to`; also reports a hit when the shape already overlaps at either end.
  SweepHit SweepBox(const Eigen::Vector3d& half_extents, const Eigen::Isometry3d& from,
                    const Eigen::Isometry3d& to, Obstacles against = Obstacles::kStructure) const;
  SweepHit SweepCapsule(double radius, double half_length, const Eigen::Isometry3d& from,
                        const Eigen::Isometry3d& to,
                        Obstacles against = Obstacles::kStructure) const;
  // Sweeps the vehicle's body box and arm capsule together along a straight flight at fixed
  // heading; `fruit_in_body` sets the arm's direction and length.
  SweepHit SweepVehicle(const VehicleEnvelope& envelope, const ApproachQuery& query, double yaw,
                        const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                        Obstacles against = Obstacles::kStructure) const;

  // A collision-free approach corridor with a line of sight, the nearest to the preferred heading.
  ApproachPlan ChooseApproach(const ApproachQuery& query, const VehicleEnvelope& envelope) const;

  int num_obstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffd::controller
