#include "eval/runner/vehicle_io.h"

#include <cmath>
#include <string>

#include "sim/world_state.h"

namespace ffd::eval {

using controller::ArmLinkParams;
using controller::kNumArmJoints;
using controller::kNumRotors;
using controller::VehicleParams;

namespace {

using RowMatrix3d = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

bool InSubtree(const mjModel* m, int body, int root) {
  for (; body > 0; body = m->body_parentid[body]) {
    if (body == root) return true;
  }
  return root == 0;
}

}  // namespace

VehicleParams VehicleParamsFromSim(const sim::WorldModel& model, const sim::Vehicle& vehicle) {
  const mjModel* m = model.mj();
  sim::WorldState state(model);
  vehicle.SetHomePose(&state);
  const mjData* d = state.mj_data();
  const int root = vehicle.root_body;
  const Eigen::Vector3d root_pos(d->xpos + 3 * root);
  const RowMatrix3d R_root = Eigen::Map<const RowMatrix3d>(d->xmat + 9 * root);
  auto to_body = [&](const mjtNum* world_point) {
    return Eigen::Vector3d(R_root.transpose() * (Eigen::Vector3d(world_point) - root_pos));
  };

  VehicleParams p;
  p.gravity = -m->opt.gravity[2];
  p.mass = model.SubtreeMass(root);

  // Inertia of the whole vehicle about its centre of mass (parallel axis theorem), body axes.
  const Eigen::Vector3d com_world(d->subtree_com + 3 * root);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int b = 0; b < m->nbody; ++b) {
    if (!InSubtree(m, b, root)) continue;
    const RowMatrix3d Ri = Eigen::Map<const RowMatrix3d>(d->ximat + 9 * b);
    const Eigen::Vector3d diag(m->body_inertia + 3 * b);
    const Eigen::Vector3d r = Eigen::Vector3d(d->xipos + 3 * b) - com_world;
    inertia +=
        Ri * diag.asDiagonal() * Ri.transpose() +
        m->body_mass[b] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  p.inertia = R_root.transpose() * inertia * R_root;

  for (int i = 0; i < kNumRotors; ++i) {
    const int a = vehicle.rotor_actuators[i];
    p.rotors[i].position = to_body(d->site_xpos + 3 * m->actuator_trnid[2 * a]);
    const double yaw = m->actuator_gear[6 * a + 5];
    p.rotors[i].spin = yaw >= 0 ? 1 : -1;
    p.yaw_moment_per_thrust = std::abs(yaw);
    p.min_thrust = m->actuator_ctrlrange[2 * a];
    p.max_thrust = m->actuator_ctrlrange[2 * a + 1];
    p.motor_time_constant = m->actuator_dynprm[mjNDYN * a];
  }

  // Arm links: upper_arm, forearm, hand (with the fingers). Everything else is the base.
  const int upper = model.BodyId("upper_arm"), fore = model.BodyId("forearm"),
            hand = model.BodyId("hand");
  const int link_body[kNumArmJoints] = {upper, fore, hand};
  Eigen::Vector3d base_moment = Eigen::Vector3d::Zero();
  double base_mass = 0;
  for (int b = 0; b < m->nbody; ++b) {
    if (!InSubtree(m, b, root) || InSubtree(m, b, upper)) continue;
    base_mass += m->body_mass[b];
    base_moment += m->body_mass[b] * to_body(d->xipos + 3 * b);
  }
  p.base_mass = base_mass;
  p.base_com = base_moment / base_mass;
  p.shoulder_position = to_body(d->xpos + 3 * upper);
  const double lengths[kNumArmJoints] = {m->body_pos[3 * fore], m->body_pos[3 * hand],
                                         m->site_pos[3 * vehicle.grasp_site]};
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int b = link_body[i];
    ArmLinkParams& link = p.arm[i];
    link.length = lengths[i];
    // This link's own mass: the hand carries its fingers; the other links only their own bodies.
    const RowMatrix3d Rb = Eigen::Map<const RowMatrix3d>(d->xmat + 9 * b);
    const Eigen::Vector3d origin(d->xpos + 3 * b);
    double mass = 0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int c = 0; c < m->nbody; ++c) {
      if (c != b && !(i == kNumArmJoints - 1 && InSubtree(m, c, b))) continue;
      mass += m->body_mass[c];
      moment += m->body_mass[c] * (Rb.transpose() * (Eigen::Vector3d(d->xipos + 3 * c) - origin));
    }
    link.mass = mass;
    link.com = Eigen::Vector2d(moment.x(), moment.z()) / mass;
    const int j = vehicle.arm_joints[i], a = vehicle.arm_actuators[i];
    link.joint_min = m->jnt_range[2 * j];
    link.joint_max = m->jnt_range[2 * j + 1];
    link.servo_stiffness = m->actuator_gainprm[mjNGAIN * a];
    link.servo_torque_limit = m->actuator_forcerange[2 * a + 1];
    p.home_arm[i] = vehicle.home_arm[i];
  }
  p.gripper_closed_travel = m->actuator_ctrlrange[2 * vehicle.gripper_actuator + 1];

  // Camera: MuJoCo's camera looks along -z with y up; OpenCV's along +z with y down.
  const int cam = vehicle.onboard_camera;
  const Eigen::Quaterniond q(m->cam_quat[4 * cam], m->cam_quat[4 * cam + 1],
                             m->cam_quat[4 * cam + 2], m->cam_quat[4 * cam + 3]);
  p.T_body_camera = Eigen::Isometry3d::Identity();
  p.T_body_camera.linear() = q.toRotationMatrix() * Eigen::Vector3d(1, -1, -1).asDiagonal();
  p.T_body_camera.translation() = Eigen::Vector3d(m->cam_pos + 3 * cam);
  return p;
}

controller::RigidState ReadTruth(const sim::Vehicle& vehicle, const sim::WorldState& state) {
  const mjData* d = state.mj_data();
  const mjtNum* q = d->qpos + vehicle.root_qpos;
  const mjtNum* v = d->qvel + vehicle.root_dof;
  controller::RigidState s;
  s.position = Eigen::Vector3d(q[0], q[1], q[2]);
  s.orientation = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  s.velocity = Eigen::Vector3d(v[0], v[1], v[2]);          // world axes
  s.angular_velocity = Eigen::Vector3d(v[3], v[4], v[5]);  // body axes (MuJoCo's free joint)
  return s;
}

controller::ImuSample ReadImu(const sim::Vehicle& vehicle, const sim::WorldState& state) {
  const mjtNum* s = state.mj_data()->sensordata;
  controller::ImuSample imu;
  imu.gyro = Eigen::Vector3d(s + vehicle.gyro_adr);
  imu.accel = Eigen::Vector3d(s + vehicle.accel_adr);
  return imu;
}

controller::ArmAngles ReadArm(const sim::Vehicle& vehicle, const sim::WorldState& state) {
  const mjModel* m = state.mj_model();
  controller::ArmAngles q{};
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] = state.mj_data()->qpos[m->jnt_qposadr[vehicle.arm_joints[i]]];
  }
  return q;
}

controller::GripperSensors ReadGripper(const sim::Vehicle& vehicle, const sim::WorldState& state) {
  const mjModel* m = state.mj_model();
  const mjData* d = state.mj_data();
  controller::GripperSensors g;
  g.touch_left = d->sensordata[vehicle.touch_left_adr];
  g.touch_right = d->sensordata[vehicle.touch_right_adr];
  g.finger_travel = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * vehicle.gripper_actuator]]];
  return g;
}

void ApplyCommand(const sim::Vehicle& vehicle, const controller::Command& command,
                  sim::WorldState* state) {
  mjData* d = state->mj_data();
  for (int i = 0; i < kNumRotors; ++i)
    d->ctrl[vehicle.rotor_actuators[i]] = command.rotor_thrust[i];
  for (int i = 0; i < kNumArmJoints; ++i)
    d->ctrl[vehicle.arm_actuators[i]] = command.arm_targets[i];
  d->ctrl[vehicle.gripper_actuator] = command.gripper;
}

void SetHoverStart(const sim::Vehicle& vehicle, const controller::VehicleParams& params,
                   sim::WorldState* state) {
  vehicle.SetHomePose(state);
  vehicle.SetRotorThrust(state, params.mass * params.gravity / kNumRotors, true);
}

}  // namespace ffd::eval
