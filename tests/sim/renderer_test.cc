#include <gtest/gtest.h>

#include <cmath>

#include "sim/renderer.h"

namespace ffd::sim {
namespace {

// A camera 3 m above a grey plane looking straight down (MuJoCo camera axes = world axes, so
// image right = world +x, image up = world +y), a red sphere and a flat blue marker placed in the
// upper left of the view.
constexpr const char* kSceneXml = R"(
<mujoco>
  <visual><quality offsamples="0"/><map znear="0.01" zfar="20"/></visual>
  <asset><material name="grey" rgba="0.5 0.5 0.5 1"/></asset>
  <worldbody>
    <light directional="true" pos="0 0 5" dir="0 0 -1" castshadow="false"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grey"/>
    <body name="ball_body" pos="0.4 -0.3 1.0">
      <geom name="ball" type="sphere" size="0.5" rgba="1 0 0 1"/>
    </body>
    <geom name="marker" type="box" pos="-0.9 0.7 0.01" size="0.12 0.12 0.01" rgba="0 0 1 1"/>
    <geom name="small" type="sphere" pos="0.8 0.6 0.3" size="0.04" rgba="0 1 0 1"/>
    <camera name="top" pos="0 0 3" xyaxes="1 0 0 0 1 0" fovy="50"/>
  </worldbody>
</mujoco>)";

constexpr int kWidth = 160, kHeight = 128;

class RendererTest : public ::testing::TestWithParam<std::string> {
 protected:
  RendererTest() : model_(WorldModel::FromXmlString(kSceneXml, "render_test")), state_(model_) {}

  Frame RenderTop(unsigned channels) {
    RendererOptions options;
    options.backend = GetParam();
    options.width = kWidth;
    options.height = kHeight;
    Renderer renderer(model_, options);
    EXPECT_EQ(renderer.backend(), GetParam());
    EXPECT_FALSE(renderer.gl_renderer().empty());
    return renderer.Render(state_, CameraSpec::Named("top"), channels);
  }

  // Pixel (column, row) of a world point through the frame's extrinsics and K.
  static Eigen::Vector2d ProjectWorld(const Frame& frame, const Eigen::Vector3d& p_world) {
    return frame.intrinsics.Project(frame.T_world_camera.inverse() * p_world);
  }

  static size_t Index(const Frame& frame, const Eigen::Vector2d& px) {
    return static_cast<size_t>(std::floor(px.y())) * frame.width() +
           static_cast<size_t>(std::floor(px.x()));
  }

  WorldModel model_;
  WorldState state_;
};

TEST_P(RendererTest, IntrinsicsFollowFovyAndResolution) {
  const Frame frame = RenderTop(kRgb);
  const double fy = 0.5 * kHeight / std::tan(0.5 * 50 * M_PI / 180);
  EXPECT_NEAR(frame.intrinsics.fy, fy, 1e-3);
  EXPECT_NEAR(frame.intrinsics.fx, fy, 1e-3);
  EXPECT_NEAR(frame.intrinsics.cx, kWidth / 2.0, 1e-6);
  EXPECT_NEAR(frame.intrinsics.cy, kHeight / 2.0, 1e-6);
  EXPECT_NEAR(frame.T_world_camera.translation().z(), 3.0, 1e-6);
  // Optical axis (camera z) points down in the world.
  EXPECT_NEAR(frame.T_world_camera.linear().col(2).z(), -1.0, 1e-6);
}

// A zoomed camera (render-dataset --zoom): the state's fovy reaches the frame's K and the
// picture, and the shared model keeps its own.
TEST_P(RendererTest, SetCameraFovyZoomsTheStatesCamera) {
  const Frame wide = RenderTop(kRgb);
  SetCameraFovy(&state_, model_.CameraId("top"), 25);
  const Frame zoomed = RenderTop(kRgb | kSegmentation);
  const double fy = 0.5 * kHeight / std::tan(0.5 * 25 * M_PI / 180);
  EXPECT_NEAR(zoomed.intrinsics.fy, fy, 1e-3);
  EXPECT_NEAR(zoomed.intrinsics.fy / wide.intrinsics.fy,
              std::tan(0.5 * 50 * M_PI / 180) / std::tan(0.5 * 25 * M_PI / 180), 1e-6);
  EXPECT_DOUBLE_EQ(model_.mj()->cam_fovy[model_.CameraId("top")], 50);
  // The ball's centre lands where the zoomed K puts it, drawn by the ball.
  const Eigen::Vector2d px = ProjectWorld(zoomed, {0.4, -0.3, 1.0});
  ASSERT_GE(px.x(), 0);
  ASSERT_LT(px.x(), kWidth);
  ASSERT_GE(px.y(), 0);
  ASSERT_LT(px.y(), kHeight);
  EXPECT_EQ(zoomed.geom_id[Index(zoomed, px)], model_.GeomId("ball"));
  EXPECT_THROW(SetCameraFovy(&state_, model_.CameraId("top"), 180), std::invalid_argument);
  EXPECT_THROW(SetCameraFovy(&state_, 7, 40), std::invalid_argument);
}

TEST_P(RendererTest, DepthOfPlaneWithinOnePercent) {
  const Frame frame = RenderTop(kDepth);
  // Every plane pixel is 3 m along the optical axis (the plane is perpendicular to it).
  for (const Eigen::Vector2d& px :
       {Eigen::Vector2d(5.5, 120.5), Eigen::Vector2d(150.5, 5.5), Eigen::Vector2d(20.5, 70.5)}) {
    EXPECT_NEAR(frame.depth[Index(frame, px)], 3.0, 0.03) << "pixel " << px.transpose();
  }
}

TEST_P(RendererTest, DepthOfSphereWithinOnePercent) {
  const Frame frame = RenderTop(kDepth | kSegmentation);
  const Eigen::Vector3d top_of_ball(0.4, -0.3,
                                    1.5);  // nearest point of the sphere below the camera
  const Eigen::Vector2d px = ProjectWorld(frame, top_of_ball);
  // Depth along the optical axis of the sphere's surface point seen through that pixel: the
  // pixel ray hits the sphere just past its top; 1.5 m to within 1 %.
  EXPECT_NEAR(frame.depth[Index(frame, px)], 1.5, 0.015);
}

TEST_P(RendererTest, KProjectsAKnownPointOntoWhereItIsDrawn) {
  const Frame frame = RenderTop(kSegmentation);
  const int small = model_.GeomId("small");
  double sum_u = 0, sum_v = 0;
  int count = 0;
  for (int v = 0; v < frame.height(); ++v) {
    for (int u = 0; u < frame.width(); ++u) {
      if (frame.geom_id[static_cast<size_t>(v) * frame.width() + u] != small) continue;
      sum_u += u + 0.5;
      sum_v += v + 0.5;
      ++count;
    }
  }
  ASSERT_GT(count, 5);
  const Eigen::Vector2d drawn(sum_u / count, sum_v / count);
  const Eigen::Vector2d projected = ProjectWorld(frame, Eigen::Vector3d(0.8, 0.6, 0.3));
  EXPECT_LT((drawn - projected).norm(), 1.0)
      << "drawn " << drawn.transpose() << " projected " << projected.transpose();
}

TEST_P(RendererTest, SegmentationIdsAreTheGeomsDrawn) {
  const Frame frame = RenderTop(kRgb | kSegmentation);
  const size_t ball_px = Index(frame, ProjectWorld(frame, {0.4, -0.3, 1.5}));
  EXPECT_EQ(frame.geom_id[ball_px], model_.GeomId("ball"));
  EXPECT_EQ(frame.body_id[ball_px], model_.BodyId("ball_body"));
  EXPECT_GT(frame.rgb[3 * ball_px], 150);  // and it is the red one
  EXPECT_LT(frame.rgb[3 * ball_px + 2], 60);
  const size_t floor_px = Index(frame, {2.5, 125.5});
  EXPECT_EQ(frame.geom_id[floor_px], model_.GeomId("floor"));
  EXPECT_EQ(frame.body_id[floor_px], 0);  // world body
}

TEST_P(RendererTest, RowZeroIsTheTopOfTheImage) {
  const Frame frame = RenderTop(kRgb | kSegmentation);
  const Eigen::Vector2d marker = ProjectWorld(frame, {-0.9, 0.7, 0.02});
  ASSERT_LT(marker.x(), kWidth / 2.0);  // upper left by construction
  ASSERT_LT(marker.y(), kHeight / 2.0);
  const size_t i = Index(frame, marker);
  EXPECT_EQ(frame.geom_id[i], model_.GeomId("marker"));
  EXPECT_GT(frame.rgb[3 * i + 2], 150) << "blue marker in the upper left";
  EXPECT_LT(frame.rgb[3 * i], 60);
  // The mirrored position (lower left) shows the floor.
  const size_t mirrored = Index(frame, {marker.x(), kHeight - marker.y()});
  EXPECT_EQ(frame.geom_id[mirrored], model_.GeomId("floor"));
}

TEST_P(RendererTest, FreeCameraSeesBackgroundAsMinusOneAndNoDepth) {
  RendererOptions options;
  options.backend = GetParam();
  options.width = kWidth;
  options.height = kHeight;
  Renderer renderer(model_, options);
  // Looking up into the empty sky (no skybox in this model) from below the scene's top.
  const Frame frame =
      renderer.Render(state_, CameraSpec::Free({0, 0, 4}, 1.0, 0, 60), kDepth | kSegmentation);
  const size_t center = static_cast<size_t>(kHeight / 2) * kWidth + kWidth / 2;
  EXPECT_EQ(frame.geom_id[center], -1);
  EXPECT_EQ(frame.body_id[center], -1);
  EXPECT_EQ(frame.depth[center], 0.0f);
}

TEST_P(RendererTest, DepthBeyondSensorRangeReadsZero) {
  RendererOptions options;
  options.backend = GetParam();
  options.width = kWidth;
  options.height = kHeight;
  options.max_depth = 2.0;  // the floor (3 m) is out of range, the top of the ball (1.5 m) is not
  Renderer renderer(model_, options);
  const Frame frame = renderer.Render(state_, CameraSpec::Named("top"), kDepth);
  EXPECT_EQ(frame.depth[Index(frame, {2.5, 125.5})], 0.0f);
  EXPECT_NEAR(frame.depth[Index(frame, ProjectWorld(frame, {0.4, -0.3, 1.5}))], 1.5, 0.015);
}

TEST_P(RendererTest, PackedDepthReadbackEqualsMujocosFloatReadback) {
  RendererOptions options;
  options.backend = GetParam();
  options.width = kWidth;
  options.height = kHeight;
  Renderer fast(model_, options);
  const Frame packed = fast.Render(state_, CameraSpec::Named("top"), kDepth);
  options.float_depth_readback = true;
  Renderer slow(model_, options);
  const Frame reference = slow.Render(state_, CameraSpec::Named("top"), kDepth);
  ASSERT_EQ(packed.depth.size(), reference.depth.size());
  for (size_t i = 0; i < packed.depth.size(); ++i) {
    // Same 24-bit values; only float vs double rounding of the normalised depth differs.
    ASSERT_NEAR(packed.depth[i], reference.depth[i], 1e-4 * reference.depth[i]) << "pixel " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RendererTest, ::testing::Values("osmesa", "egl"),
                         [](const auto& param_info) { return param_info.param; });

TEST(GlContextTest, UnknownBackendListsTheValidOnes) {
  try {
    GlContext::Create("vulkan");
    FAIL();
  } catch (const RendererError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'vulkan'"), std::string::npos) << message;
    EXPECT_NE(message.find("osmesa"), std::string::npos) << message;
    EXPECT_NE(message.find("egl"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ffd::sim
