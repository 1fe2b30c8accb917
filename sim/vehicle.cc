#include "sim/vehicle.h"

#include <string>

namespace ffd::sim {
namespace {

int SensorAdr(const WorldModel& model, const std::string& name) {
  return model.mj()->sensor_adr[model.SensorId(name)];
}

}  // namespace

Vehicle Vehicle::Find(const WorldModel& model) {
  const mjModel* m = model.mj();
  Vehicle v;
  v.root_body = model.BodyId("vehicle");
  const int root_joint = model.JointId("vehicle_root");
  v.root_qpos = m->jnt_qposadr[root_joint];
  v.root_dof = m->jnt_dofadr[root_joint];
  const char* rotors[kNumRotors] = {"rotor_fl", "rotor_fr", "rotor_bl", "rotor_br"};
  for (int i = 0; i < kNumRotors; ++i) v.rotor_actuators[i] = model.ActuatorId(rotors[i]);
  const char* arm[kNumArmJoints] = {"shoulder", "elbow", "wrist"};
  for (int i = 0; i < kNumArmJoints; ++i) {
    v.arm_actuators[i] = model.ActuatorId(arm[i]);
    v.arm_joints[i] = model.JointId(arm[i]);
  }
  v.gripper_actuator = model.ActuatorId("gripper");
  v.gyro_adr = SensorAdr(model, "imu_gyro");
  v.accel_adr = SensorAdr(model, "imu_accel");
  v.touch_left_adr = SensorAdr(model, "touch_left");
  v.touch_right_adr = SensorAdr(model, "touch_right");
  v.onboard_camera = model.CameraId("onboard");
  v.grasp_site = model.SiteId("grasp_center");
  const int home = mj_name2id(m, mjOBJ_NUMERIC, "vehicle_home_arm");
  if (home < 0 || m->numeric_size[home] != kNumArmJoints) {
    throw ModelError(model.source() +
                     ": custom numeric 'vehicle_home_arm' with 3 values is missing");
  }
  for (int i = 0; i < kNumArmJoints; ++i) v.home_arm[i] = m->numeric_data[m->numeric_adr[home] + i];
  v.mass = model.SubtreeMass(v.root_body);
  v.max_rotor_thrust = m->actuator_ctrlrange[2 * v.rotor_actuators[0] + 1];
  return v;
}

void Vehicle::SetHomePose(WorldState* state) const {
  const mjModel* m = state->mj_model();
  mjData* d = state->mj_data();
  for (int i = 0; i < kNumArmJoints; ++i) {
    d->qpos[m->jnt_qposadr[arm_joints[i]]] = home_arm[i];
    d->ctrl[arm_actuators[i]] = home_arm[i];
  }
  d->ctrl[gripper_actuator] = 0;
  mj_forward(m, d);
}

void Vehicle::SetRotorThrust(WorldState* state, double thrust_per_rotor,
                             bool settle_motor_lag) const {
  const mjModel* m = state->mj_model();
  mjData* d = state->mj_data();
  for (int a : rotor_actuators) {
    d->ctrl[a] = thrust_per_rotor;
    if (settle_motor_lag && m->actuator_dyntype[a] != mjDYN_NONE) {
      d->act[a - (m->nu - m->na)] = thrust_per_rotor;
    }
  }
}

}  // namespace ffd::sim
