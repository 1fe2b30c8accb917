#include "tests/controller/sim_harness.h"

#include <fstream>
#include <sstream>

#include "tests/controller/vehicle_params_from_sim.h"

namespace ffd::controller::testing {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

sim::WorldModel Load(const std::string& scene_xml) {
  if (scene_xml.empty()) return sim::WorldModel::FromFile(VehicleMjcfPath());
  return sim::WorldModel::FromXmlString(scene_xml, "controller_test_scene",
                                        {{"aerial_manipulator.xml", ReadFile(VehicleMjcfPath())}});
}

}  // namespace

std::string VehicleScene(const std::string& body_xml, const std::string& extra_xml) {
  return R"(<mujoco><include file="aerial_manipulator.xml"/>
    <option cone="elliptic" impratio="10"/><worldbody>)" +
         body_xml + "</worldbody>" + extra_xml + "</mujoco>";
}

SimHarness::SimHarness(const std::string& scene_xml)
    : model_(Load(scene_xml)),
      vehicle_(sim::Vehicle::Find(model_)),
      state_(model_),
      params_(VehicleParamsFromSim(model_, vehicle_)) {
  ResetToHover();
}

void SimHarness::ResetToHover() {
  state_.Reset();
  vehicle_.SetHomePose(&state_);
  vehicle_.SetRotorThrust(&state_, params_.mass * params_.gravity / kNumRotors, true);
}

RigidState SimHarness::Truth() const {
  const mjData* d = state_.mj_data();
  const mjtNum* q = d->qpos + vehicle_.root_qpos;
  const mjtNum* v = d->qvel + vehicle_.root_dof;
  RigidState s;
  s.position = Eigen::Vector3d(q[0], q[1], q[2]);
  s.orientation = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  s.velocity = Eigen::Vector3d(v[0], v[1], v[2]);          // world axes
  s.angular_velocity = Eigen::Vector3d(v[3], v[4], v[5]);  // body axes (MuJoCo's free joint)
  return s;
}

ImuSample SimHarness::Imu() const {
  const mjtNum* s = state_.mj_data()->sensordata;
  ImuSample imu;
  imu.gyro = Eigen::Vector3d(s + vehicle_.gyro_adr);
  imu.accel = Eigen::Vector3d(s + vehicle_.accel_adr);
  return imu;
}

ArmAngles SimHarness::Arm() const {
  const mjModel* m = state_.mj_model();
  ArmAngles q{};
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] = state_.mj_data()->qpos[m->jnt_qposadr[vehicle_.arm_joints[i]]];
  }
  return q;
}

GripperSensors SimHarness::Gripper() const {
  const mjModel* m = state_.mj_model();
  const mjData* d = state_.mj_data();
  GripperSensors g;
  g.touch_left = d->sensordata[vehicle_.touch_left_adr];
  g.touch_right = d->sensordata[vehicle_.touch_right_adr];
  g.finger_travel = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * vehicle_.gripper_actuator]]];
  return g;
}

void SimHarness::Apply(const Command& command) {
  mjData* d = state_.mj_data();
  for (int i = 0; i < kNumRotors; ++i)
    d->ctrl[vehicle_.rotor_actuators[i]] = command.rotor_thrust[i];
  for (int i = 0; i < kNumArmJoints; ++i)
    d->ctrl[vehicle_.arm_actuators[i]] = command.arm_targets[i];
  d->ctrl[vehicle_.gripper_actuator] = command.gripper;
}

}  // namespace ffd::controller::testing
