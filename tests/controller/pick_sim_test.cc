// One whole pick in MuJoCo physics through the Controller's Observation -> Command interface: a
// fruit on a breakable stem, seen by an oracle camera (the fruit sphere ray-cast into a depth image
// from the true camera pose, boxed by its silhouette), odometry through the nominal error model.
// The vehicle moves only by rotor thrusts; the fruit is held only by finger contact.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <vector>

#include "controller/controller.h"
#include "controller/odometry_error_model.h"
#include "controller/scan_pattern.h"
#include "sim/frame.h"
#include "tests/controller/sim_harness.h"

namespace ffd::controller {
namespace {

constexpr double kFruitRadius = 0.035;  // m

struct PickCase {
  Eigen::Vector3d fruit;  // m, world
  unsigned seed;          // odometry errors and detection noise
  double box_jitter = 0;  // px, standard deviation of each box edge
  double dropout = 0;     // probability that a frame has no detection
  bool trunk = false;     // a trunk where a direct approach would stop
};

// The trunk: vertical, 0.35 m short of the fruit on the line from the start and 0.2 m to its side:
// clear of the camera's view from the start, but where the vehicle would stop on a direct approach.
StaticObstacle TrunkFor(const Eigen::Vector3d& fruit) {
  const Eigen::Vector3d dir = Eigen::Vector3d(fruit.x(), fruit.y(), 0).normalized();
  const Eigen::Vector3d side(-dir.y(), dir.x(), 0);
  const Eigen::Vector3d base = fruit - 0.35 * dir + 0.2 * side;
  return StaticObstacle::Cylinder({base.x(), base.y(), 0}, {base.x(), base.y(), 3.5}, 0.06, 1);
}

std::string PickScene(const PickCase& c) {
  std::ostringstream body;
  body << "<body name=\"fruit\" pos=\"" << c.fruit.x() << " " << c.fruit.y() << " " << c.fruit.z()
       << "\"><freejoint name=\"fruit\"/><geom name=\"fruit\" type=\"sphere\" size=\""
       << kFruitRadius << "\" mass=\"0.15\" condim=\"4\" friction=\"1.0 0.02 0.001\"/></body>";
  if (c.trunk) {
    const StaticObstacle t = TrunkFor(c.fruit);
    const Eigen::Vector3d p = t.pose.translation();
    body << "<geom name=\"trunk\" type=\"cylinder\" pos=\"" << p.x() << " " << p.y() << " " << p.z()
         << "\" size=\"" << t.size.x() << " " << t.size.y() << "\"/>";
  }
  return testing::VehicleScene(body.str(), R"(<equality><weld name="stem" body1="fruit"/></equality>
      <custom><numeric name="breakable:stem" data="8"/></custom>)");
}

// The oracle camera: depth of the fruit sphere alone and its silhouette box.
struct OracleCamera {
  sim::Intrinsics intrinsics = sim::Intrinsics::FromFovy(57.6, 320, 256);
  std::vector<float> depth = std::vector<float>(320 * 256, 0.0f);

  // Returns false when the fruit covers no pixel.
  bool Render(const Eigen::Isometry3d& T_world_camera, const Eigen::Vector3d& fruit,
              Detection* box) {
    std::fill(depth.begin(), depth.end(), 0.0f);
    const Eigen::Vector3d c = T_world_camera.inverse() * fruit;
    if (c.z() <= kFruitRadius) return false;
    const Eigen::Matrix3d K_inv = intrinsics.K().inverse();
    *box = {1e9, 1e9, -1e9, -1e9, 0.95};
    bool any = false;
    for (int v = 0; v < intrinsics.height; ++v) {
      for (int u = 0; u < intrinsics.width; ++u) {
        const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(u + 0.5, v + 0.5, 1);
        const double a = ray.squaredNorm(), b = -2 * ray.dot(c),
                     cc = c.squaredNorm() - kFruitRadius * kFruitRadius;
        const double disc = b * b - 4 * a * cc;
        if (disc < 0) continue;
        depth[v * intrinsics.width + u] = static_cast<float>((-b - std::sqrt(disc)) / (2 * a));
        box->box.x0 = std::min<double>(box->box.x0, u);
        box->box.y0 = std::min<double>(box->box.y0, v);
        box->box.x1 = std::max<double>(box->box.x1, u + 1);
        box->box.y1 = std::max<double>(box->box.y1, v + 1);
        any = true;
      }
    }
    return any;
  }
};

class PickSimTest : public ::testing::TestWithParam<PickCase> {};

TEST_P(PickSimTest, PicksOneFruitOffABreakableStemAndDropsItInTheBin) {
  const PickCase& c = GetParam();
  testing::SimHarness sim(PickScene(c));
  const VehicleParams& params = sim.params();
  ControllerConfig config;
  config.flight.odometry_latency = OdometryErrorParams{}.latency;
  config.localisation.centre_behind_surface = kFruitRadius;
  config.mission.takeoff_height = 0.3;
  config.mission.scan = SpinScan({0, 0, 1.8}, 8);
  config.mission.bin = {-0.6, 0, 1.2};
  config.mission.fruit_mass = 0.15;
  std::vector<StaticObstacle> obstacles;
  if (c.trunk) obstacles.push_back(TrunkFor(c.fruit));
  Controller controller(params, config, obstacles);
  OdometryErrorModel odometry(OdometryErrorParams{}, c.seed);
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> jitter(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);
  const int trunk_geom = c.trunk ? sim.model().GeomId("trunk") : -1;
  int trunk_contacts = 0;
  OracleCamera camera;

  const mjModel* m = sim.state().mj_model();
  const int fruit_body = sim.model().BodyId("fruit");
  const int fruit_qpos = m->jnt_qposadr[sim.model().JointId("fruit")];
  double next_frame = 0, held_since = -1, longest_hold = 0, peak_carry_tilt = 0, peak_tilt_time = 0;
  std::vector<Detection> detections;
  const double frame_period = 1.0 / 30;
  MissionPhase last_phase = MissionPhase::kIdle;
  while (sim.time() < 60 && controller.mission().attempts().empty()) {
    const double t = sim.time();
    Observation obs;
    obs.time = t;
    const RigidState truth = sim.Truth();
    obs.odometry = odometry.Apply(t, truth);
    obs.imu = sim.Imu();
    obs.arm_angles = sim.Arm();
    obs.gripper = sim.Gripper();
    if (t >= next_frame - 1e-9) {
      next_frame += frame_period;
      Eigen::Isometry3d T_wb = Eigen::Isometry3d::Identity();
      T_wb.linear() = truth.orientation.toRotationMatrix();
      T_wb.translation() = truth.position;
      const Eigen::Vector3d fruit(sim.state().mj_data()->xpos + 3 * fruit_body);
      Detection box;
      detections.clear();
      if (camera.Render(T_wb * params.T_body_camera, fruit, &box) && uniform(rng) >= c.dropout) {
        box.box.x0 += c.box_jitter * jitter(rng);
        box.box.y0 += c.box_jitter * jitter(rng);
        box.box.x1 += c.box_jitter * jitter(rng);
        box.box.y1 += c.box_jitter * jitter(rng);
        detections.push_back(box);
      }
      obs.camera.time = t;
      obs.camera.width = camera.intrinsics.width;
      obs.camera.height = camera.intrinsics.height;
      obs.camera.depth = camera.depth.data();
      obs.camera.K = camera.intrinsics.K();
      obs.camera.T_body_camera = params.T_body_camera;
      obs.detections = detections;
    }
    sim.Apply(controller.Update(obs));
    sim.Step();
    ASSERT_FALSE(sim.state().health().Diverged()) << "t = " << t;
    for (int k = 0; k < sim.state().mj_data()->ncon; ++k) {
      const mjContact& con = sim.state().mj_data()->contact[k];
      if (con.geom1 == trunk_geom || con.geom2 == trunk_geom) ++trunk_contacts;
    }
    if (controller.mission().phase() != last_phase) {
      last_phase = controller.mission().phase();
      std::cout << "t " << t << " s: " << MissionPhaseName(last_phase) << "\n";
    }
    // Truth: held = stem broken, fruit between the pads (within 4 cm of the grasp centre; the
    // pads are 9 cm long) and both pads touching it.
    const Eigen::Vector3d fruit(sim.state().mj_data()->qpos + fruit_qpos);
    const Eigen::Vector3d grasp(sim.state().mj_data()->site_xpos + 3 * sim.vehicle().grasp_site);
    const sim::WorldState& st = sim.state();
    const bool held = st.welds()[0].released && (fruit - grasp).norm() < 0.04 &&
                      st.mj_data()->sensordata[sim.vehicle().touch_left_adr] > 0.3 &&
                      st.mj_data()->sensordata[sim.vehicle().touch_right_adr] > 0.3;
    if (held) {
      const double tilt = std::acos(std::clamp(
          (truth.orientation.toRotationMatrix() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
      if (tilt > peak_carry_tilt) peak_tilt_time = t;
      peak_carry_tilt = std::max(peak_carry_tilt, tilt);
    }
    if (held && held_since < 0) held_since = t;
    if (!held) held_since = -1;
    if (held_since >= 0) longest_hold = std::max(longest_hold, t - held_since);
  }
  ASSERT_FALSE(controller.mission().attempts().empty()) << "no attempt finished in 60 s";
  const Attempt& attempt = controller.mission().attempts()[0];
  const sim::WeldStatus& stem = sim.state().welds()[0];
  std::cout << "attempt: " << OutcomeName(attempt.outcome) << " after "
            << attempt.end_time - attempt.start_time << " s; stem released " << stem.released
            << " (peak force " << stem.peak_force << " N) at t " << stem.release_time
            << " s; held for " << longest_hold << " s, peak tilt while carrying " << peak_carry_tilt
            << " rad at t " << peak_tilt_time << " s\n";
  EXPECT_EQ(attempt.outcome, Outcome::kSuccess);
  EXPECT_EQ(trunk_contacts, 0) << "touched the trunk";
  if (c.trunk) {
    std::cout << "approach heading " << controller.mission().plan().yaw
              << " rad (direct: " << std::atan2(c.fruit.y(), c.fruit.x()) << "), "
              << controller.mission().plan().free_headings << " of 16 headings free\n";
    // The direct heading would stop the vehicle on the trunk: the planner must have turned away.
    const double direct = std::atan2(c.fruit.y(), c.fruit.x());
    EXPECT_GT(std::abs(std::remainder(controller.mission().plan().yaw - direct, 2 * M_PI)), 0.3);
  }
  EXPECT_TRUE(stem.released);
  EXPECT_GT(longest_hold, 2.0) << "'picked': detached and held for 2 s";
  // Only contact holds the fruit: the stem is the sole equality constraint on it.
  for (int e = 0; e < m->neq; ++e) {
    if (m->eq_obj1id[e] == fruit_body || m->eq_obj2id[e] == fruit_body) {
      EXPECT_EQ(std::string(m->names + m->name_eqadr[e]), "stem");
    }
  }
}

// Fruit ahead, to the side and behind the start, low and high; detections exact, then jittered
// (3 px per box edge) with 30 % of frames missed; then a trunk beside the fruit.
INSTANTIATE_TEST_SUITE_P(
    Placements, PickSimTest,
    ::testing::Values(PickCase{{1.3, 0.05, 1.7}, 314}, PickCase{{0.9, -0.6, 1.5}, 2718},
                      PickCase{{-0.8, 0.9, 2.0}, 1618}, PickCase{{1.6, 1.2, 1.9}, 4669},
                      PickCase{{0.5, -1.4, 1.6}, 5772}, PickCase{{1.3, 0.05, 1.7}, 11, 3.0, 0.3},
                      PickCase{{-0.9, -0.7, 1.8}, 12, 3.0, 0.3},
                      PickCase{{1.3, 0.05, 1.7}, 21, 0, 0, true},
                      PickCase{{0.6, 1.1, 1.6}, 22, 3.0, 0.3, true}));

}  // namespace
}  // namespace ffd::controller
