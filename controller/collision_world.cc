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

// Bullet collision filter groups: a query's mask selects what it sees.
constexpr int kStructureGroup = 1, kFoliageGroup = 2;
int MaskOf(Obstacles against) {
  return against == Obstacles::kStructure ? kStructureGroup : kStructureGroup | kFoliageGroup;
}

// An ellipsoid as the convex hull of points on a latitude-longitude grid, pushed out so the hull
// contains the ellipsoid (the planner must not see less than is there).
std::unique_ptr<btCollisionShape> EllipsoidHull(const Eigen::Vector3d& semi_axes) {
  constexpr int kRings = 8, kSegments = 16;
  const double out = 1 / (std::cos(M_PI / (2 * kRings)) * std::cos(M_PI / kSegments));
  auto hull = std::make_unique<btConvexHullShape>();
  for (int i = 0; i <= kRings; ++i) {
    const double lat = M_PI * (static_cast<double>(i) / kRings - 0.5);
    for (int j = 0; j < (i == 0 || i == kRings ? 1 : kSegments); ++j) {
      const double lon = 2 * M_PI * j / kSegments;
      const Eigen::Vector3d d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                              std::sin(lat));
      hull->addPoint(ToBt(out * semi_axes.cwiseProduct(d)), false);
    }
  }
  hull->setMargin(0);  // Bullet's default 4 cm would lie outside the points
  hull->recalcLocalAabb();
  return hull;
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
    case StaticObstacle::Shape::kEllipsoid:
      return EllipsoidHull(o.size);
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

  SweepHit Sweep(btConvexShape* shape, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                 Obstacles against) {
    SweepHit out;
    for (const Eigen::Isometry3d* end : {&from, &to}) {
      btCollisionObject probe;
      probe.setCollisionShape(shape);
      probe.setWorldTransform(ToBt(*end));
      probe.setUserIndex(-2);
      OverlapCallback overlap;
      overlap.m_collisionFilterMask = MaskOf(against);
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
    cb.m_collisionFilterMask = MaskOf(against);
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
    impl_->world.addCollisionObject(object.get(), o.foliage ? kFoliageGroup : kStructureGroup,
                                    kStructureGroup | kFoliageGroup);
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
  cb.m_collisionFilterMask = kStructureGroup;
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
                                  const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                                  Obstacles against) const {
  btBoxShape box(ToBt(half_extents));
  return impl_->Sweep(&box, from, to, against);
}

SweepHit CollisionWorld::SweepCapsule(double radius, double half_length,
                                      const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                                      Obstacles against) const {
  btCapsuleShapeZ capsule(radius, 2 * half_length);
  return impl_->Sweep(&capsule, from, to, against);
}

SweepHit CollisionWorld::SweepVehicle(const VehicleEnvelope& envelope, const ApproachQuery& query,
                                      double yaw, const Eigen::Vector3d& from,
                                      const Eigen::Vector3d& to, Obstacles against) const {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto body_pose = [&](const Eigen::Vector3d& origin) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = origin + R * envelope.body_centre;
    return T;
  };
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(envelope.margin);
  SweepHit body =
      SweepBox(envelope.body_half_extents + margin, body_pose(from), body_pose(to), against);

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
                                    arm_pose(from), arm_pose(to), against);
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
  bool found = false, start_in_foliage = false;
  for (double offset : offsets) {
    const double yaw = std::remainder(query.preferred_yaw + offset, 2 * M_PI);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d stop = query.fruit - R * query.fruit_in_body;
    const Eigen::Vector3d start = stop - query.corridor_length * R.col(0);
    if (SweepVehicle(envelope, query, yaw, start, stop).hit) continue;
    best.free_headings += 1;
    if (found && !start_in_foliage) continue;
    if (!LineOfSight(stop + R * query.camera_in_body, query.fruit, query.fruit_radius)) continue;
    // A corridor starting out of the foliage is preferred: the flight to a start inside a crown
    // has to cut through it.
    const bool in_foliage =
        SweepVehicle(envelope, query, yaw, start, start, Obstacles::kStructureAndFoliage).hit;
    if (found && in_foliage) continue;
    found = true;
    start_in_foliage = in_foliage;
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
