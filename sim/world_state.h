// Everything that changes during one episode: MuJoCo's mjData, the state of breakable welds and
// counted simulator anomalies. One WorldState per episode and per thread; many can share a model.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "sim/world_model.h"

namespace ffd::sim {

// Simulator anomalies counted while stepping, never thrown: an episode that diverges ends with a
// status and the run goes on (ARCHITECTURE.md, error tiers).
struct SimHealth {
  int unstable_steps = 0;    // MuJoCo's bad-qacc warning: the solver diverged and reset mjData
  int bad_state_steps = 0;   // NaN or huge values in qpos / qvel, ours or MuJoCo's checks
  int contact_overflow = 0;  // contact or constraint buffers full (contacts were dropped)
  int bad_ctrl_steps = 0;    // NaN commands rejected by MuJoCo
  bool Diverged() const { return unstable_steps > 0 || bad_state_steps > 0; }
};

// State of one breakable weld during an episode.
struct WeldStatus {
  bool released = false;
  double release_time = -1;  // s, simulation time of the step that released it
  double peak_force = 0;     // N, largest linear constraint force seen while intact
  double last_force = 0;     // N, at the last step
};

class WorldState {
 public:
  explicit WorldState(const WorldModel& model);
  ~WorldState();
  WorldState(const WorldState&) = delete;
  WorldState& operator=(const WorldState&) = delete;
  WorldState(WorldState&&) noexcept;
  WorldState& operator=(WorldState&&) noexcept;

  // Back to the model's initial configuration (qpos0, keyframe 0 if present), welds intact.
  void Reset();

  // This episode's model: identical to the shared one except for which constraints are active.
  // MuJoCo 2.2.2 keeps eq_active in mjModel, so releasing a weld needs an episode-owned copy.
  const mjModel* mj_model() const { return model_; }
  mjData* mj_data() { return data_; }
  const mjData* mj_data() const { return data_; }

  double time() const { return data_->time; }  // s
  const SimHealth& health() const { return health_; }
  const std::vector<WeldStatus>& welds() const { return welds_; }  // parallel to breakable_welds()
  const WorldModel& model() const { return shared_; }

 private:
  friend void Step(const WorldModel& model, WorldState* state, const std::vector<double>& ctrl);
  friend void Step(const WorldModel& model, WorldState* state);
  void AfterStep();

  WorldModel shared_;  // a cheap handle: shares the compiled mjModel
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  SimHealth health_;
  std::vector<WeldStatus> welds_;
  int warning_seen_[mjNWARNING] = {};
};

// Advances one physics step of model.timestep() with the given actuator commands (size nu).
void Step(const WorldModel& model, WorldState* state, const std::vector<double>& ctrl);
// Advances one physics step with the commands already in mj_data()->ctrl.
void Step(const WorldModel& model, WorldState* state);

// Recomputes positions, velocities and sensor readings from qpos and qvel without advancing time
// (mj_forward): after a pose was set by hand, before the first observation.
void Forward(WorldState* state);

// Sets the external force on `body` (N, world frame, at its centre of mass), kept until set again;
// the external torque is left as it is.
void SetBodyForce(WorldState* state, int body, const Eigen::Vector3d& force);

// Sets model camera `camera`'s (its id) vertical field of view in `state`'s own model (deg, in
// (0, 180); else std::invalid_argument): what the camera sees, not the physics. For zoomed
// dataset views (render-dataset --zoom).
void SetCameraFovy(WorldState* state, int camera, double fovy_deg);

// A rigid velocity: angular (rad/s) and linear (m/s), both in world orientation.
struct Twist {
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
};
// The velocity of model camera `camera` (its id) at the camera's position.
Twist CameraVelocity(const WorldState& state, int camera);

// The normal force (N) of the current step's contact `k` (index into mjData::contact).
double ContactNormalForce(const WorldState& state, int k);

}  // namespace ffd::sim
