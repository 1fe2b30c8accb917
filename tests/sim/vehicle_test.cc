#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "ffdtb/source_dir.h"
#include "sim/vehicle.h"

namespace ffd::sim {
namespace {

constexpr double kGravity = 9.81;

std::string VehiclePath() { return FFDTB_SOURCE_DIR "/assets/vehicle/aerial_manipulator.xml"; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The vehicle bolted to the world (as on a test stand) with a free sphere to grasp.
WorldModel GraspStand(double fruit_radius, double fruit_mass) {
  std::ostringstream xml;
  xml << R"(<mujoco><include file="aerial_manipulator.xml"/>
    <option cone="elliptic" impratio="10"/>
    <worldbody><body name="fruit" pos="0 0 0"><freejoint name="fruit"/>
      <geom name="fruit" type="sphere" size=")"
      << fruit_radius << R"(" mass=")" << fruit_mass
      << R"(" condim="4" friction="1.0 0.02 0.001"/></body></worldbody>
    <equality><weld name="stand" body1="vehicle"/></equality></mujoco>)";
  return WorldModel::FromXmlString(xml.str(), "grasp_stand",
                                   {{"aerial_manipulator.xml", ReadFile(VehiclePath())}});
}

Eigen::Vector3d SiteInBody(const mjData* d, int site, int body) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * body);
  const Eigen::Vector3d p(d->site_xpos + 3 * site), origin(d->xpos + 3 * body);
  return R.transpose() * (p - origin);
}

class VehicleTest : public ::testing::Test {
 protected:
  VehicleTest() : model_(WorldModel::FromFile(VehiclePath())), vehicle_(Vehicle::Find(model_)) {}
  WorldModel model_;
  Vehicle vehicle_;
};

TEST_F(VehicleTest, MassIsRealistic) {
  EXPECT_GE(vehicle_.mass, 1.5);
  EXPECT_LE(vehicle_.mass, 3.0);
}

TEST_F(VehicleTest, ThrustToWeightAtLeastTwo) {
  const double max_thrust = Vehicle::kNumRotors * vehicle_.max_rotor_thrust;
  EXPECT_GE(max_thrust / (vehicle_.mass * kGravity), 2.0);
}

TEST_F(VehicleTest, GripperReachesAQuarterMetreBeyondTheRotorDiscs) {
  const mjModel* m = model_.mj();
  double rotor_front = -1e9;  // most forward point of any rotor disc, vehicle frame
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = m->names + m->name_geomadr[g];
    if (std::string(name).rfind("rotor_disc", 0) == 0) {
      rotor_front = std::max(rotor_front, m->geom_pos[3 * g] + m->geom_size[3 * g]);
    }
  }
  ASSERT_GT(rotor_front, 0.2);
  WorldState state(model_);
  vehicle_.SetHomePose(&state);
  const double home_reach =
      SiteInBody(state.mj_data(), vehicle_.grasp_site, vehicle_.root_body).x() - rotor_front;
  EXPECT_GE(home_reach, 0.25) << "home pose";
  for (int j : vehicle_.arm_joints) state.mj_data()->qpos[m->jnt_qposadr[j]] = 0;  // straight out
  mj_forward(m, state.mj_data());
  const double full_reach =
      SiteInBody(state.mj_data(), vehicle_.grasp_site, vehicle_.root_body).x() - rotor_front;
  EXPECT_GE(full_reach, 0.35) << "full extension";
}

// Lets the arm servos settle under gravity with the vehicle held still (a test stand), so that
// the open-loop check sees the vehicle's mass properties, not the servos' transient.
void SettleArmOnStand(const WorldModel& model, const Vehicle& vehicle, WorldState* state) {
  mjData* d = state->mj_data();
  double pose[7];
  std::copy(d->qpos + vehicle.root_qpos, d->qpos + vehicle.root_qpos + 7, pose);
  for (int i = 0; i < static_cast<int>(0.5 / model.timestep()); ++i) {
    Step(model, state);
    std::copy(pose, pose + 7, d->qpos + vehicle.root_qpos);
    std::fill(d->qvel + vehicle.root_dof, d->qvel + vehicle.root_dof + 6, 0.0);
  }
  mj_forward(model.mj(), d);
}

TEST_F(VehicleTest, HoversOpenLoopUnderEqualThrust) {
  WorldState state(model_);
  vehicle_.SetHomePose(&state);
  vehicle_.SetRotorThrust(&state, vehicle_.mass * kGravity / 4, /*settle_motor_lag=*/true);
  SettleArmOnStand(model_, vehicle_, &state);
  const Eigen::Vector3d start(state.mj_data()->qpos + vehicle_.root_qpos);
  for (int i = 0; i < static_cast<int>(1.0 / model_.timestep()); ++i) Step(model_, &state);
  const mjData* d = state.mj_data();
  const Eigen::Vector3d drift = Eigen::Vector3d(d->qpos + vehicle_.root_qpos) - start;
  // Bounded drift: mass, centre of mass and rotor geometry agree to well under 1 cm in 1 s.
  EXPECT_LT(drift.norm(), 0.01) << drift.transpose();
  const Eigen::Quaterniond q(d->qpos[vehicle_.root_qpos + 3], d->qpos[vehicle_.root_qpos + 4],
                             d->qpos[vehicle_.root_qpos + 5], d->qpos[vehicle_.root_qpos + 6]);
  EXPECT_LT(2 * std::acos(std::min(1.0, std::abs(q.w()))), 0.5 * M_PI / 180) << "tilted";
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "MuJoCo warning " << w;
}

TEST_F(VehicleTest, ImuReadsGravityAtRest) {
  WorldState state(model_);
  vehicle_.SetHomePose(&state);
  vehicle_.SetRotorThrust(&state, vehicle_.mass * kGravity / 4, true);
  SettleArmOnStand(model_, vehicle_, &state);
  for (int i = 0; i < 50; ++i) Step(model_, &state);
  const mjtNum* accel = state.mj_data()->sensordata + vehicle_.accel_adr;
  EXPECT_NEAR(accel[2], kGravity, 0.05);  // specific force of a hovering body points up
  EXPECT_NEAR(std::hypot(accel[0], accel[1]), 0.0, 0.05);
}

// Holds a fruit of the given size and 250 g by finger friction alone for 2 s.
void ExpectHoldsFruit(double radius) {
  const WorldModel model = GraspStand(radius, 0.25);
  const Vehicle vehicle = Vehicle::Find(model);
  WorldState state(model);
  vehicle.SetHomePose(&state);
  mjData* d = state.mj_data();
  const int fruit_qpos = model.mj()->jnt_qposadr[model.JointId("fruit")];
  for (int i = 0; i < 3; ++i) d->qpos[fruit_qpos + i] = d->site_xpos[3 * vehicle.grasp_site + i];
  // Fingers start 2 mm from the fruit (open, they are 50 mm from the centre each), then close
  // fully: the actuator's force limit, not the position, sets the grip.
  const double finger_start = 0.05 - radius - 0.002;
  d->qpos[model.mj()->jnt_qposadr[model.JointId("finger_left")]] = finger_start;
  d->qpos[model.mj()->jnt_qposadr[model.JointId("finger_right")]] = finger_start;
  d->ctrl[vehicle.gripper_actuator] = 0.048;
  mj_forward(model.mj(), d);
  const int seconds_closing = 1, seconds_holding = 2;
  for (int i = 0; i < static_cast<int>((seconds_closing + seconds_holding) / model.timestep());
       ++i) {
    Step(model, &state);
  }
  const Eigen::Vector3d fruit(d->qpos + fruit_qpos), center(d->site_xpos + 3 * vehicle.grasp_site);
  EXPECT_LT((fruit - center).norm(), 0.01) << "radius " << radius << ": fruit slipped";
  EXPECT_GT(d->sensordata[vehicle.touch_left_adr], 0.5);
  EXPECT_GT(d->sensordata[vehicle.touch_right_adr], 0.5);
  EXPECT_FALSE(state.health().Diverged());
}

TEST(GripperTest, Holds250gFruitOf6cmByFriction) { ExpectHoldsFruit(0.03); }
TEST(GripperTest, Holds250gFruitOf9cmByFriction) { ExpectHoldsFruit(0.045); }

}  // namespace
}  // namespace ffd::sim
