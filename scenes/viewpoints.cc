#include "scenes/viewpoints.h"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

#include "sim/vehicle.h"

namespace ffd::scenes {

void SetVehiclePose(const sim::WorldModel& model, sim::WorldState* state,
                    const Eigen::Vector3d& position, double yaw, double pitch) {
  const sim::Vehicle vehicle = sim::Vehicle::Find(model);
  vehicle.SetHomePose(state);
  mjData* d = state->mj_data();
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY());
  double* qpos = d->qpos + vehicle.root_qpos;
  for (int i = 0; i < 3; ++i) qpos[i] = position[i];
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  for (int i = 0; i < 6; ++i) d->qvel[vehicle.root_dof + i] = 0;
  mj_forward(state->mj_model(), d);
}

Viewpoint SampleViewpoint(const SceneInfo& info, const ViewpointOptions& o, Rng& rng) {
  if (info.faces.empty())
    throw std::invalid_argument("SampleViewpoint: the scene has no work faces");
  Viewpoint v;
  v.face = static_cast<int>(rng.UniformInt(0, static_cast<std::int64_t>(info.faces.size()) - 1));
  const WorkFace& face = info.faces[v.face];
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(face.normal).normalized();
  const double standoff = face.min_standoff + rng.Uniform(o.standoff_min, o.standoff_max);
  const double along = rng.Uniform(-1, 1) * o.lateral_jitter * face.half_width;
  const double up = standoff * std::tan(o.camera_tilt) + rng.Uniform(-1, 1) * o.height_jitter;
  v.position = face.center + standoff * face.normal + along * lateral + Eigen::Vector3d(0, 0, up);
  v.position.z() = std::max(0.4, v.position.z());
  v.yaw = std::atan2(-face.normal.y(), -face.normal.x()) + rng.Uniform(-1, 1) * o.yaw_jitter;
  v.pitch = rng.Uniform(-1, 1) * o.pitch_jitter;
  return v;
}

}  // namespace ffd::scenes
