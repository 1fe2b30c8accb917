#include "sim/world_state.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ffd::sim {
namespace {

constexpr double kHugeValue = 1e8;  // MuJoCo's own mjMAXVAL is 1e10; we flag earlier

bool AllFinite(const mjtNum* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i]) || std::abs(values[i]) > kHugeValue) return false;
  }
  return true;
}

}  // namespace

WorldState::WorldState(const WorldModel& model) : shared_(model) {
  model_ = mj_copyModel(nullptr, model.mj());
  data_ = mj_makeData(model_);
  if (!model_ || !data_)
    throw std::runtime_error(model.source() + ": out of memory creating state");
  welds_.resize(model.breakable_welds().size());
  Reset();
}

WorldState::~WorldState() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

WorldState::WorldState(WorldState&& other) noexcept : shared_(other.shared_) {
  *this = std::move(other);
}

WorldState& WorldState::operator=(WorldState&& other) noexcept {
  if (this == &other) return *this;
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
  shared_ = other.shared_;
  model_ = other.model_;
  data_ = other.data_;
  health_ = other.health_;
  welds_ = std::move(other.welds_);
  std::copy(std::begin(other.warning_seen_), std::end(other.warning_seen_), warning_seen_);
  other.model_ = nullptr;
  other.data_ = nullptr;
  return *this;
}

void WorldState::Reset() {
  const mjModel* shared = shared_.mj();
  for (int i = 0; i < model_->neq; ++i) model_->eq_active[i] = shared->eq_active[i];
  if (model_->nkey > 0) {
    mj_resetDataKeyframe(model_, data_, 0);
  } else {
    mj_resetData(model_, data_);
  }
  mj_forward(model_, data_);
  health_ = SimHealth{};
  for (auto& w : welds_) w = WeldStatus{};
  for (int i = 0; i < mjNWARNING; ++i) warning_seen_[i] = data_->warning[i].number;
}

void WorldState::AfterStep() {
  auto new_warnings = [this](int kind) {
    int delta = data_->warning[kind].number - warning_seen_[kind];
    warning_seen_[kind] = data_->warning[kind].number;
    return delta;
  };
  int unstable = new_warnings(mjWARN_BADQACC);
  int bad_state = new_warnings(mjWARN_BADQPOS) + new_warnings(mjWARN_BADQVEL);
  health_.contact_overflow += new_warnings(mjWARN_CONTACTFULL) + new_warnings(mjWARN_CNSTRFULL);
  health_.bad_ctrl_steps += new_warnings(mjWARN_BADCTRL) > 0 ? 1 : 0;
  if (unstable > 0) health_.unstable_steps += 1;
  if (bad_state > 0 || !AllFinite(data_->qpos, model_->nq) || !AllFinite(data_->qvel, model_->nv)) {
    health_.bad_state_steps += 1;
  }

  // Breakable welds: efc_force holds the constraint forces of the step just taken. A weld has 6
  // rows (3 linear, 3 angular); the linear rows are the force through the weld in world axes.
  const auto& specs = shared_.breakable_welds();
  if (specs.empty()) return;
  std::vector<double> force2(specs.size(), 0.0), torque2(specs.size(), 0.0);
  std::vector<int> rows_seen(specs.size(), 0);
  for (int r = 0; r < data_->nefc; ++r) {
    if (data_->efc_type[r] != mjCNSTR_EQUALITY) continue;
    const int eq = data_->efc_id[r];
    for (size_t w = 0; w < specs.size(); ++w) {
      if (specs[w].equality_id != eq) continue;
      const double f = data_->efc_force[r];
      (rows_seen[w] < 3 ? force2[w] : torque2[w]) += f * f;
      rows_seen[w] += 1;
    }
  }
  for (size_t w = 0; w < specs.size(); ++w) {
    WeldStatus& status = welds_[w];
    if (status.released) continue;
    status.last_force = std::sqrt(force2[w]);
    status.peak_force = std::max(status.peak_force, status.last_force);
    const bool over_force = status.last_force > specs[w].max_force;
    const bool over_torque = specs[w].max_torque > 0 && std::sqrt(torque2[w]) > specs[w].max_torque;
    if (over_force || over_torque) {
      status.released = true;
      status.release_time = data_->time;
      model_->eq_active[specs[w].equality_id] = 0;
    }
  }
}

void Step(const WorldModel& model, WorldState* state, const std::vector<double>& ctrl) {
  if (static_cast<int>(ctrl.size()) != state->model_->nu) {
    throw std::invalid_argument(
        model.source() + ": Step got " + std::to_string(ctrl.size()) +
        " actuator commands, the model has nu = " + std::to_string(state->model_->nu));
  }
  std::copy(ctrl.begin(), ctrl.end(), state->data_->ctrl);
  Step(model, state);
}

void Step(const WorldModel& model, WorldState* state) {
  if (model.mj() != state->shared_.mj()) {
    throw std::invalid_argument("Step: the state was made from another WorldModel than " +
                                model.source());
  }
  mj_step(state->model_, state->data_);
  state->AfterStep();
}

void Forward(WorldState* state) { mj_forward(state->mj_model(), state->mj_data()); }

void SetBodyForce(WorldState* state, int body, const Eigen::Vector3d& force) {
  mjtNum* applied = state->mj_data()->xfrc_applied + 6 * body;
  for (int i = 0; i < 3; ++i) applied[i] = force[i];
}

void SetCameraFovy(WorldState* state, int camera, double fovy_deg) {
  const mjModel* m = state->mj_model();
  if (camera < 0 || camera >= m->ncam)
    throw std::invalid_argument("camera id " + std::to_string(camera) + " is not in [0, " +
                                std::to_string(m->ncam) + ")");
  if (!(fovy_deg > 0 && fovy_deg < 180))
    throw std::invalid_argument("camera fovy " + std::to_string(fovy_deg) +
                                " deg is not in (0, 180)");
  // The state's model is its own copy (mj_model); the renderer reads cam_fovy per frame.
  const_cast<mjModel*>(m)->cam_fovy[camera] = fovy_deg;
}

Twist CameraVelocity(const WorldState& state, int camera) {
  mjtNum v[6];  // rotation then translation
  mj_objectVelocity(state.mj_model(), state.mj_data(), mjOBJ_CAMERA, camera, v, 0);
  Twist twist;
  twist.angular = Eigen::Vector3d(v[0], v[1], v[2]);
  twist.linear = Eigen::Vector3d(v[3], v[4], v[5]);
  return twist;
}

double ContactNormalForce(const WorldState& state, int k) {
  mjtNum f[6];  // normal, then the two tangential and three torsional / rolling components
  mj_contactForce(state.mj_model(), state.mj_data(), k, f);
  return f[0];
}

}  // namespace ffd::sim
