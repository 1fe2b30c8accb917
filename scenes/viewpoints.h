// Where the vehicle looks from: placing it in a state, and sampling plausible inspection
// viewpoints in front of a scene's work faces (standoff, height, yaw and pitch jitter).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "scenes/rng.h"
#include "scenes/scene_info.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::scenes {

// Sets the vehicle's free joint to `position` (m) with heading `yaw` and nose-down `pitch` (rad,
// positive = nose down), zero velocity, arm at home, and recomputes kinematics (mj_forward).
void SetVehiclePose(const sim::WorldModel& model, sim::WorldState* state,
                    const Eigen::Vector3d& position, double yaw, double pitch);

struct ViewpointOptions {
  double standoff_min = 0.8;  // m, camera to the work face centre plane (beyond face.min_standoff)
  double standoff_max = 1.1;  // m
  double height_jitter =
      0.25;  // m, +- around the face centre height (after the camera-tilt offset)
  double lateral_jitter = 1.0;  // fraction of the face half width
  double yaw_jitter = 0.25;     // rad, +-
  double pitch_jitter = 0.08;   // rad, +-
  double camera_tilt = 0.349;   // rad, the onboard camera's downward tilt (assets/vehicle: 20 deg)
};

struct Viewpoint {
  int face = -1;              // index into SceneInfo::faces
  Eigen::Vector3d position;   // m, vehicle body origin
  double yaw = 0, pitch = 0;  // rad
};

// Samples one viewpoint in front of a random work face. The standoff is measured from the face
// centre along its normal; the vehicle is raised so the tilted camera looks at the face centre.
Viewpoint SampleViewpoint(const SceneInfo& info, const ViewpointOptions& options, Rng& rng);

}  // namespace ffd::scenes
