#include "eval/runner/episode_setup.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ffd::eval {
namespace {

using controller::StaticObstacle;
using scenes::StaticShape;

constexpr int kScanFaces = 1;  // the spawn pose's face: its fruit are all on breakable stems

// Horizontal unit vector along a work face (normal rotated 90 degrees about z).
Eigen::Vector3d Tangent(const Eigen::Vector3d& normal) { return {-normal.y(), normal.x(), 0}; }

// The work face a spawn pose looks at: facing it (normal against the heading), the nearest.
const scenes::WorkFace* FaceOf(const scenes::SceneInfo& info, const scenes::SpawnPose& pose) {
  const Eigen::Vector3d heading(std::cos(pose.yaw), std::sin(pose.yaw), 0);
  const scenes::WorkFace* best = nullptr;
  double best_d = 1e9;
  for (const scenes::WorkFace& f : info.faces) {
    const double d = (pose.position - f.center).head<2>().norm();
    // In front of it, facing it (both faces of an orchard tree share the crown's centre).
    if (f.normal.dot(heading) < -0.9 && (pose.position - f.center).dot(f.normal) > 0 &&
        d < best_d) {
      best_d = d;
      best = &f;
    }
  }
  return best;
}

StaticObstacle ObstacleFrom(const StaticShape& s, int id) {
  StaticObstacle o;
  o.id = id;
  o.pose.translation() = s.position;
  o.pose.linear() = s.orientation.normalized().toRotationMatrix();
  o.size = s.size;
  switch (s.kind) {
    case StaticShape::Kind::kBox:
      o.shape = StaticObstacle::Shape::kBox;
      break;
    case StaticShape::Kind::kCapsule:
      o.shape = StaticObstacle::Shape::kCapsule;
      break;
    case StaticShape::Kind::kCylinder:
      o.shape = StaticObstacle::Shape::kCylinder;
      break;
    case StaticShape::Kind::kSphere:
      o.shape = StaticObstacle::Shape::kSphere;
      break;
    case StaticShape::Kind::kEllipsoid:
      o.shape = StaticObstacle::Shape::kEllipsoid;
      break;
    case StaticShape::Kind::kPlane:  // a 2 cm slab behind the plane's face (local z)
      o.shape = StaticObstacle::Shape::kBox;
      o.size = {s.size.x(), s.size.y(), 0.01};
      o.pose.translation() = s.position - 0.01 * (o.pose.linear() * Eigen::Vector3d::UnitZ());
      break;
  }
  return o;
}

}  // namespace

std::vector<StaticObstacle> StaticObstaclesFromScene(const scenes::SceneInfo& info) {
  std::vector<StaticObstacle> out;
  for (size_t i = 0; i < info.structure.size(); ++i) {
    const StaticShape& s = info.structure[i];
    if (s.role == "ground" || s.role == "floor") continue;
    out.push_back(ObstacleFrom(s, static_cast<int>(i)));
  }
  // Foliage after the structure, its ids continuing the structure's.
  for (size_t i = 0; i < info.foliage.size(); ++i) {
    out.push_back(ObstacleFrom(info.foliage[i], static_cast<int>(info.structure.size() + i)));
    out.back().foliage = true;
  }
  return out;
}

Eigen::AlignedBox3d WorkAreaForScene(const scenes::SceneInfo& info, int spawn) {
  Eigen::AlignedBox3d area;
  for (int k = spawn; k < std::min<int>(spawn + kScanFaces, static_cast<int>(info.spawn.size()));
       ++k) {
    const scenes::WorkFace* face = FaceOf(info, info.spawn[k]);
    if (!face) continue;
    const Eigen::Vector3d t = Tangent(face->normal), up = Eigen::Vector3d::UnitZ();
    // Margins: fruit hang below a crown's or tier's extent and lobes reach past its half width
    // (a tighter box left every orchard fruit out: no_detection in 7 of 7 episodes).
    for (const double a : {-1.0, 1.0}) {
      for (const double b : {-1.0, 1.0}) {
        const Eigen::Vector3d p = face->center + a * (face->half_width + 0.3) * t +
                                  (b > 0 ? face->half_height + 0.3 : -face->half_height - 0.6) * up;
        // Out to where the crown or rack ends (min_standoff less its 0.45 m clearance, plus
        // 0.25 m: the orchard's face centre is the crown's centre), 0.5 m into it.
        area.extend(p + (face->min_standoff - 0.2) * face->normal);
        area.extend(p - 0.5 * face->normal);
      }
    }
  }
  return area;
}

std::vector<controller::ScanWaypoint> ScanForScene(const scenes::SceneInfo& info, int spawn) {
  std::vector<controller::ScanWaypoint> scan;
  for (int k = spawn; k < std::min<int>(spawn + kScanFaces, static_cast<int>(info.spawn.size()));
       ++k) {
    const scenes::SpawnPose& pose = info.spawn[k];
    const scenes::WorkFace* face = FaceOf(info, pose);
    const double half = face ? face->half_width : 0.5;
    const Eigen::Vector3d t = face ? Tangent(face->normal) : Eigen::Vector3d::UnitY();
    for (const double s : {0.0, -0.5, 0.5}) {
      scan.push_back({pose.position + s * half * t, pose.yaw});
    }
  }
  return scan;
}

controller::ControllerConfig ControllerConfigForScene(const scenes::SceneInfo& info,
                                                      const scenes::SceneSpec& spec,
                                                      const EpisodeConfig& config) {
  if (config.spawn < 0 || config.spawn >= static_cast<int>(info.spawn.size())) {
    throw std::invalid_argument("spawn: " + std::to_string(config.spawn) +
                                " is out of range; the scene has " +
                                std::to_string(info.spawn.size()) + " spawn poses");
  }
  if (info.bins.empty()) throw std::invalid_argument("scene '" + info.type + "' has no bin");
  controller::ControllerConfig c;
  c.flight.odometry_latency = config.odometry.latency;
  c.localisation.centre_behind_surface = spec.fruit.radius_mean;
  c.localisation.max_depth = 2.5;  // m: farther, 320x256 boxes of 5-8 px give no usable depth
  const double r = spec.fruit.radius_mean;
  c.mission.fruit_mass = spec.fruit.density * 4.0 / 3.0 * M_PI * r * r * r;
  c.mission.fruit_radius = r + 2 * spec.fruit.radius_std;
  // The vehicle starts hovering at the spawn pose: no climb, and a crash is the body origin
  // below 0.3 m above the ground (the skids hang 0.25 m below it), not below the start.
  c.mission.takeoff_height = 0;
  c.mission.min_altitude = info.spawn[config.spawn].position.z() - 0.3;
  c.mission.scan = ScanForScene(info, config.spawn);
  c.mission.work_area = WorkAreaForScene(info, config.spawn);
  c.mission.bin = info.bins.front().center;
  c.mission.drop_height = 0.3;
  const ControllerOverrides& o = config.controller;
  if (o.min_detection_score) c.min_detection_score = *o.min_detection_score;
  if (o.min_track_score) c.mission.min_score = *o.min_track_score;
  if (o.bearing_updates) c.bearing_updates = *o.bearing_updates;
  if (o.visibility_aware_misses) c.visibility_aware_misses = *o.visibility_aware_misses;
  if (o.servo_speed) c.mission.servo_speed = *o.servo_speed;
  if (o.max_pull_force) c.mission.max_pull_force = *o.max_pull_force;
  if (o.pull_timeout) c.mission.pull_timeout = *o.pull_timeout;
  if (o.attempt_timeout) c.mission.attempt_timeout = *o.attempt_timeout;
  if (o.drop_height) c.mission.drop_height = *o.drop_height;
  return c;
}

std::vector<std::string> FindFruitAttachments(const sim::WorldModel& model,
                                              const scenes::SceneInfo& info) {
  std::vector<sim::ContactOnlyBody> fruit;
  for (const scenes::FruitInfo& f : info.fruit) {
    if (!f.body.empty()) fruit.push_back({f.body, f.stem_weld});
  }
  return sim::FindAttachments(model, fruit, "fruit");
}

}  // namespace ffd::eval
