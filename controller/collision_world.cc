#include "controller/collision_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ffd::controller {
namespace {

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btTransform ToBt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                          R(2, 2));
  return btTransform(basis, ToBt(T.translation()));
}

std::unique_ptr<btCollisionShape> MakeShape(const StaticObstacle& o) {
  switch (o.shape) {
    case StaticObstacle::Shape::kBox:
      return std::make_unique<btBoxShape>(ToBt(o.size));
    case StaticObstacle::Shape::kCapsule:
      return std::make_unique<btCapsuleShapeZ>(o.size.x(), 2 * o.size.y());
    case StaticObstacle::Shape::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(o.size.x(), o.size.x(), o.size.y()));
    case StaticObstacle::Shape::kSphere:
      return std::make_unique<btSphereShape>(o.size.x());
  }
  return nullptr;
}

// Reports whether a shape placed somewhere penetrates anything.
struct OverlapCallback : btCollisionWorld::ContactResultCallback {
  bool hit = false;
  int obstacle_id = -1;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (cp.getDistance() < 0) {
      hit = true;
      const btCollisionObject* other = a->getCollisionObject()->getUserIndex() == -2
                                           ? b->getCollisionObject()
                                           : a->getCollisionObject();
      obstacle_id = other->getUserIndex();
    }
    return 0;
  }
};

// Pose of a capsule (along its z) from a to b.
Eigen::Isometry3d SegmentPose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = 0.5 * (a + b);
  T.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix();
  return T;
}

}  // namespace

const char* ApproachStatusName(ApproachStatus status) {
  switch (status) {
    case ApproachStatus::kFound:
      return "found";
    case ApproachStatus::kBlocked:
      return "blocked";
    case ApproachStatus::kNoLineOfSight:
      return "no_line_of_sight";
  }
  return "unknown";
}

// Members in construction order; the world goes first on destruction, while its objects live.
struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  btCollisionWorld world{&dispatcher, &broadphase, &config};

  SweepHit Sweep(btConvexShape* shape, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
    SweepHit out;
    for (const Eigen::Isometry3d* end : {&from, &to}) {
      btCollisionObject probe;
      probe.setCollisionShape(shape);
      probe.setWorldTransform(ToBt(*end));
      probe.setUserIndex(-2);
      OverlapCallback overlap;
      world.contactTest(&probe, overlap);
      if (overlap.hit) {
        out.hit = true;
        out.fraction = end == &from ? 0 : std::min(out.fraction, 1.0);
        out.obstacle_id = overlap.obstacle_id;
        if (end == &from) return out;
      }
    }
    const btTransform a = ToBt(from), b = ToBt(to);
    if ((from.translation() - to.translation()).norm() < 1e-9) return out;
    btCollisionWorld::ClosestConvexResultCallback cb(a.getOrigin(), b.getOrigin());
    world.convexSweepTest(shape, a, b, cb);
    if (cb.hasHit() && cb.m_closestHitFraction < out.fraction) {
      out.hit = true;
      out.fraction = cb.m_closestHitFraction;
      out.obstacle_id = cb.m_hitCollisionObject->getUserIndex();
    }
    return out;
  }
};

CollisionWorld::CollisionWorld(const std::vector<StaticObstacle>& obstacles)
    : impl_(std::make_unique<Impl>()) {
  for (const StaticObstacle& o : obstacles) {
    auto shape = MakeShape(o);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(ToBt(o.pose));
    object->setUserIndex(o.id);
    impl_->world.addCollisionObject(object.get());
    impl_->shapes.push_back(std::move(shape));
    impl_->objects.push_back(std::move(object));
  }
  impl_->world.updateAabbs();
}

CollisionWorld::~CollisionWorld() {
  for (auto& object : impl_->objects) impl_->world.removeCollisionObject(object.get());
}

int CollisionWorld::num_obstacles() const { return static_cast<int>(impl_->objects.size()); }

RayHit CollisionWorld::Ray(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  btCollisionWorld::ClosestRayResultCallback cb(ToBt(from), ToBt(to));
  impl_->world.rayTest(ToBt(from), ToBt(to), cb);
  RayHit hit;
  if (cb.hasHit()) {
    hit.hit = true;
    hit.fraction = cb.m_closestHitFraction;
    hit.point = from + hit.fraction * (to - from);
    hit.obstacle_id = cb.m_collisionObject->getUserIndex();
  }
  return hit;
}

bool CollisionWorld::LineOfSight(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                 double ignore_near_target) const {
  const double length = (to - from).norm();
  if (length <= ignore_near_target) return true;
  const Eigen::Vector3d end = to - ignore_near_target * (to - from) / length;
  return !Ray(from, end).hit;
}

SweepHit CollisionWorld::SweepBox(const Eigen::Vector3d& half_extents,
                                  const Eigen::Isometry3d& from,
                                  const Eigen::Isometry3d& to) const {
  btBoxShape box(ToBt(half_extents));
  return impl_->Sweep(&box, from, to);
}

SweepHit CollisionWorld::SweepCapsule(double radius, double half_length,
                                      const Eigen::Isometry3d& from,
                                      const Eigen::Isometry3d& to) const {
  btCapsuleShapeZ capsule(radius, 2 * half_length);
  return impl_->Sweep(&capsule, from, to);
}

SweepHit CollisionWorld::SweepVehicle(const VehicleEnvelope& envelope, const ApproachQuery& query,
                                      double yaw, const Eigen::Vector3d& from,
                                      const Eigen::Vector3d& to) const {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto body_pose = [&](const Eigen::Vector3d& origin) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = origin + R * envelope.body_centre;
    return T;
  };
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(envelope.margin);
  SweepHit body = SweepBox(envelope.body_half_extents + margin, body_pose(from), body_pose(to));

  // The arm: a capsule from the shoulder toward the fruit, stopping short of it.
  const Eigen::Vector3d reach = query.fruit_in_body - query.shoulder_in_body;
  const double length = std::max(0.0, reach.norm() - query.arm_clear_of_fruit);
  const Eigen::Vector3d a = query.shoulder_in_body, b = a + length * reach.normalized();
  const Eigen::Isometry3d arm_local = SegmentPose(a, b);
  auto arm_pose = [&](const Eigen::Vector3d& origin) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R * arm_local.linear();
    T.translation() = origin + R * arm_local.translation();
    return T;
  };
  const SweepHit arm = SweepCapsule(envelope.arm_radius + envelope.margin, 0.5 * length,
                                    arm_pose(from), arm_pose(to));
  return arm.fraction < body.fraction ? arm : body;
}

ApproachPlan CollisionWorld::ChooseApproach(const ApproachQuery& query,
                                            const VehicleEnvelope& envelope) const {
  const int n = std::max(1, query.num_headings);
  std::vector<double> offsets(n);
  for (int i = 0; i < n; ++i) offsets[i] = std::remainder(2 * M_PI * i / n, 2 * M_PI);
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](double a, double b) { return std::abs(a) < std::abs(b); });
  ApproachPlan best;
  bool found = false;
  for (double offset : offsets) {
    const double yaw = std::remainder(query.preferred_yaw + offset, 2 * M_PI);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d stop = query.fruit - R * query.fruit_in_body;
    const Eigen::Vector3d start = stop - query.corridor_length * R.col(0);
    if (SweepVehicle(envelope, query, yaw, start, stop).hit) continue;
    best.free_headings += 1;
    if (found) continue;
    if (!LineOfSight(stop + R * query.camera_in_body, query.fruit, query.fruit_radius)) continue;
    found = true;
    best.status = ApproachStatus::kFound;
    best.yaw = yaw;
    best.start = start;
    best.stop = stop;
  }
  if (!found) {
    best.status =
        best.free_headings > 0 ? ApproachStatus::kNoLineOfSight : ApproachStatus::kBlocked;
  }
  return best;
}

}  // namespace ffd::controller
