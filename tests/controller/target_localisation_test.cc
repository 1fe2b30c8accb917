#include "controller/target_localisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controller/vehicle_params.h"

namespace ffd::controller {
namespace {

// A 320 x 256 depth image of one sphere (the onboard camera's intrinsics, fovy 57.6 deg), rendered
// by ray casting, and the detection box around its silhouette.
struct SphereScene {
  static constexpr int kWidth = 320, kHeight = 256;
  std::vector<float> depth = std::vector<float>(kWidth * kHeight, 0.0f);
  CameraView camera;
  RigidState odometry;
  Detection box{1e9, 1e9, -1e9, -1e9, 0.9};

  SphereScene(const Eigen::Vector3d& centre_world, double radius, double background) {
    const double f = 0.5 * kHeight / std::tan(0.5 * 57.6 * M_PI / 180);
    camera.time = 0;
    camera.width = kWidth;
    camera.height = kHeight;
    camera.depth = depth.data();
    camera.K << f, 0, 0.5 * kWidth, 0, f, 0.5 * kHeight, 0, 0, 1;
    camera.T_body_camera = VehicleParams::DefaultCameraPose();
    odometry.position = {1.0, 2.0, 1.5};
    odometry.orientation = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
    Eigen::Isometry3d T_wb = Eigen::Isometry3d::Identity();
    T_wb.linear() = odometry.orientation.toRotationMatrix();
    T_wb.translation() = odometry.position;
    const Eigen::Vector3d c = (T_wb * camera.T_body_camera).inverse() * centre_world;
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const Eigen::Vector3d ray = camera.K.inverse() * Eigen::Vector3d(u + 0.5, v + 0.5, 1);
        // |s ray - c| = radius, nearest s > 0; depth is s (ray has z = 1).
        const double a = ray.squaredNorm(), b = -2 * ray.dot(c),
                     cc = c.squaredNorm() - radius * radius;
        const double disc = b * b - 4 * a * cc;
        float d = static_cast<float>(background);
        if (disc >= 0) {
          d = static_cast<float>((-b - std::sqrt(disc)) / (2 * a));
          box.box.x0 = std::min<double>(box.box.x0, u);
          box.box.y0 = std::min<double>(box.box.y0, v);
          box.box.x1 = std::max<double>(box.box.x1, u + 1);
          box.box.y1 = std::max<double>(box.box.y1, v + 1);
        }
        depth[v * kWidth + u] = d;
      }
    }
  }
};

TEST(TargetLocalisationTest, RecoversTheFruitCentreFromBoxAndDepth) {
  const Eigen::Vector3d fruit(1.0 + 1.2 * std::cos(0.7), 2.0 + 1.2 * std::sin(0.7), 1.2);
  const SphereScene scene(fruit, 0.035, 4.0);
  ASSERT_LT(scene.box.box.x0, scene.box.box.x1) << "sphere not in view";
  LocalisationParams params;
  params.centre_behind_surface = 0.035;
  const LocalisedTarget t = LocaliseDetection(scene.box, scene.camera, scene.odometry, params);
  ASSERT_TRUE(t.ok()) << LocalisationStatusName(t.status);
  // Within 1 cm: the central region's median surface is a little behind the nearest point.
  EXPECT_LT((t.p_world - fruit).norm(), 0.01) << t.p_world.transpose();
}

TEST(TargetLocalisationTest, IgnoresTheBackgroundAroundTheFruit) {
  const Eigen::Vector3d fruit(1.0 + 0.9 * std::cos(0.7), 2.0 + 0.9 * std::sin(0.7), 1.3);
  const SphereScene scene(fruit, 0.04, 0.0);  // no depth behind it (sky)
  LocalisationParams params;
  params.centre_behind_surface = 0.04;
  params.central_fraction = 1.0;  // the whole box, corners included
  const LocalisedTarget t = LocaliseDetection(scene.box, scene.camera, scene.odometry, params);
  ASSERT_TRUE(t.ok());
  EXPECT_LT((t.p_world - fruit).norm(), 0.02);
}

// A fruit should be seen when it is in the image, in range and not behind something nearer;
// the box's ray passes through it (a bearing for the tracker).
TEST(TargetLocalisationTest, ShouldSeeAFruitInViewButNotOneHiddenOrOutOfView) {
  const Eigen::Vector3d fruit(1.0 + 1.2 * std::cos(0.7), 2.0 + 1.2 * std::sin(0.7), 1.2);
  SphereScene scene(fruit, 0.035, 4.0);
  LocalisationParams params;
  params.centre_behind_surface = 0.035;
  EXPECT_TRUE(ShouldSee(fruit, scene.camera, scene.odometry, params));
  // Behind the vehicle, and far to one side: out of view.
  const Eigen::Vector3d behind = 2 * scene.odometry.position - fruit;
  EXPECT_FALSE(ShouldSee(behind, scene.camera, scene.odometry, params));
  const Eigen::Vector3d aside =
      scene.odometry.position + 1.2 * Eigen::Vector3d(std::cos(0.7 + 1.2), std::sin(0.7 + 1.2), 0);
  EXPECT_FALSE(ShouldSee(aside, scene.camera, scene.odometry, params));
  // A fruit 40 cm behind this one, on the same ray: hidden by it.
  Eigen::Vector3d origin, direction;
  BoxRay(scene.box, scene.camera, scene.odometry, &origin, &direction);
  EXPECT_LT((fruit - origin).cross(direction).norm(), 0.005) << "the ray passes through the fruit";
  EXPECT_NEAR(SizeRange(scene.box, scene.camera, params), (fruit - origin).norm(), 0.1)
      << "the box's size alone puts the fruit within 10 cm at 1.2 m";
  const Eigen::Vector3d hidden = fruit + 0.4 * direction;
  EXPECT_FALSE(ShouldSee(hidden, scene.camera, scene.odometry, params));
  // With a hole in the depth image there, nothing says it is hidden: seen.
  std::fill(scene.depth.begin(), scene.depth.end(), 0.0f);
  EXPECT_TRUE(ShouldSee(hidden, scene.camera, scene.odometry, params));
}

TEST(TargetLocalisationTest, ReportsBoxesWithoutDepthOrOutsideTheImage) {
  const SphereScene scene({0, 0, -10}, 0.03, 0.0);  // behind the camera: nothing in view
  Detection inside{100, 100, 120, 120, 0.8}, outside{400, 300, 420, 320, 0.8};
  EXPECT_EQ(LocaliseDetection(inside, scene.camera, scene.odometry, {}).status,
            LocalisationStatus::kNoDepth);
  EXPECT_EQ(LocaliseDetection(outside, scene.camera, scene.odometry, {}).status,
            LocalisationStatus::kOutsideImage);
}

// A fruit whose lower part the gripper hides gives a flat box whose centre is not the fruit's.
TEST(TargetLocalisationTest, RefusesFlatBoxesOfPartlyHiddenFruit) {
  const SphereScene scene({0, 0, 1}, 0.04, 0.0);
  Detection flat{150, 118, 170, 126, 0.9};  // 20 x 8 px
  EXPECT_EQ(LocaliseDetection(flat, scene.camera, scene.odometry, {}).status,
            LocalisationStatus::kPartial);
}

// A leaf 10 cm in front of the fruit across part of the box: the median alone would take the
// leaf's depth (or split the two). The fruit's own surface is the region's farthest layer, so
// the fruit is placed by it while it holds a quarter of the central region's readings, and
// refused once the leaf covers more (or with layers turned off, as before).
TEST(TargetLocalisationTest, PlacesAFruitBehindALeafByItsFarthestDepthLayer) {
  const Eigen::Vector3d fruit(1.0 + 1.2 * std::cos(0.7), 2.0 + 1.2 * std::sin(0.7), 1.3);
  SphereScene scene(fruit, 0.04, 4.0);
  LocalisationParams params;
  params.centre_behind_surface = 0.04;
  const LocalisedTarget clear = LocaliseDetection(scene.box, scene.camera, scene.odometry, params);
  ASSERT_TRUE(clear.ok());
  EXPECT_FALSE(clear.layered);
  const int u_mid = static_cast<int>(0.5 * (scene.box.box.x0 + scene.box.box.x1));
  const auto behind_leaf = [&](int to) {
    SphereScene leafy(fruit, 0.04, 4.0);
    for (int v = static_cast<int>(leafy.box.box.y0); v < static_cast<int>(leafy.box.box.y1); ++v) {
      for (int u = static_cast<int>(leafy.box.box.x0); u < to; ++u) {
        float& d = leafy.depth[v * SphereScene::kWidth + u];
        d = std::min(d, static_cast<float>(scene.depth[v * SphereScene::kWidth + u_mid] - 0.1));
      }
    }
    return leafy;
  };
  // The leaf over a quarter, then half of the box's central region (its middle half).
  for (int to : {u_mid - 2, u_mid}) {
    const SphereScene leafy = behind_leaf(to);
    const LocalisedTarget t = LocaliseDetection(leafy.box, leafy.camera, leafy.odometry, params);
    ASSERT_TRUE(t.ok()) << "leaf to u = " << to;
    EXPECT_TRUE(t.layered);
    EXPECT_NEAR(t.depth, clear.depth, 0.004) << "leaf to u = " << to;
    EXPECT_LT((t.p_world - fruit).norm(), 0.01) << "leaf to u = " << to;
    LocalisationParams old = params;
    old.min_layer_fraction = 0;
    EXPECT_EQ(LocaliseDetection(leafy.box, leafy.camera, leafy.odometry, old).status,
              LocalisationStatus::kMixedDepth);
  }
  // The leaf over all but an eighth of the central region: the fruit's layer is too small to
  // trust and the leaf's is not the farthest, so the box is refused as before.
  const SphereScene hidden = behind_leaf(u_mid + 3);
  EXPECT_EQ(LocaliseDetection(hidden.box, hidden.camera, hidden.odometry, params).status,
            LocalisationStatus::kMixedDepth);
}

// The vehicle's own gripper, near the camera, hides the bottom third of a fruit at the stop: the
// box of what is seen is cut at the bottom, and its centre lies above the fruit's. The edge past
// which something nearer lies is the cut one, so the centre goes a half-width above the top edge.
TEST(TargetLocalisationTest, RecentresABoxCutBySomethingNearerAtOneEdge) {
  const Eigen::Vector3d fruit(1.0 + 0.5 * std::cos(0.7), 2.0 + 0.5 * std::sin(0.7), 1.4);
  SphereScene scene(fruit, 0.04, 4.0);
  LocalisationParams params;
  params.centre_behind_surface = 0.04;
  const double height = scene.box.box.y1 - scene.box.box.y0;
  const int cut = static_cast<int>(scene.box.box.y1 - height / 3);
  for (int v = cut; v < SphereScene::kHeight; ++v)
    for (int u = 0; u < SphereScene::kWidth; ++u) scene.depth[v * SphereScene::kWidth + u] = 0.3f;
  Detection seen = scene.box;
  seen.box.y1 = cut;
  const LocalisedTarget t = LocaliseDetection(seen, scene.camera, scene.odometry, params);
  ASSERT_TRUE(t.ok()) << LocalisationStatusName(t.status);
  EXPECT_LT((t.p_world - fruit).norm(), 0.004);
  params.recentre_cut_boxes = false;
  const LocalisedTarget centred = LocaliseDetection(seen, scene.camera, scene.odometry, params);
  ASSERT_TRUE(centred.ok());
  EXPECT_GT((centred.p_world - fruit).norm(), 0.01) << "the box centre alone is a sixth of D off";
  // Cut the same way with nothing nearer past the edge (the fruit's own dark side, say): no
  // edge is known to be cut, so the box centre stands.
  SphereScene plain(fruit, 0.04, 4.0);
  params.recentre_cut_boxes = true;
  const LocalisedTarget unknown = LocaliseDetection(seen, plain.camera, plain.odometry, params);
  ASSERT_TRUE(unknown.ok());
  EXPECT_NEAR((unknown.p_world - centred.p_world).norm(), 0, 1e-9);
}

// FFD's second box on a fruit (no NMS) is a duplicate of the higher-scored one; a neighbour's
// box that only touches it is not; 0 turns the merging off.
TEST(DuplicateBoxesTest, DropsTheLowerScoredOfTwoBoxesOnOneFruit) {
  const std::vector<Detection> boxes = {
      {{100, 100, 120, 120}, 0.6},  // the fruit, a lower-scored copy of box 1
      {{101, 101, 121, 121}, 0.9},  // the fruit
      {{118, 100, 138, 120}, 0.8},  // its neighbour: IoU 2/38 with box 1
      {{300, 50, 310, 60}, 0.4},    // alone
  };
  const std::vector<bool> duplicate = DuplicateBoxes(boxes, 0.5);
  EXPECT_EQ(duplicate, (std::vector<bool>{true, false, false, false}));
  EXPECT_EQ(DuplicateBoxes(boxes, 0), std::vector<bool>(4, false));
  // Equal scores: the earlier box is kept.
  const std::vector<Detection> tie = {{{0, 0, 10, 10}, 0.5}, {{0, 0, 10, 10}, 0.5}};
  EXPECT_EQ(DuplicateBoxes(tie, 0.5), (std::vector<bool>{false, true}));
}

}  // namespace
}  // namespace ffd::controller
