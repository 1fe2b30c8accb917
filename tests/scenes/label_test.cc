#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>

#include "scenes/coco.h"
#include "scenes/dataset.h"
#include "scenes/label.h"
#include "scenes/registry.h"
#include "scenes/viewpoints.h"
#include "sim/renderer.h"

namespace ffd::scenes {
namespace {

sim::RendererOptions Small() {
  sim::RendererOptions options;
  options.width = 160;
  options.height = 128;
  return options;
}

TEST(LabelTest, BoxIsTheExtentOfTheFruitsVisiblePixels) {
  const SceneBundle bundle = Generate(DefaultSpec("orchard"), 5);
  const sim::WorldModel model = Compile(bundle);
  sim::WorldState state(model);
  const SpawnPose& pose = bundle.info.spawn.front();
  SetVehiclePose(model, &state, pose.position, pose.yaw, 0);
  sim::Renderer renderer(model, Small());
  const sim::Frame frame =
      renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kSegmentation);
  const GroundTruth gt = Labeler(model, bundle.info).Label(frame, state);
  int checked = 0;
  for (const FruitLabel& l : gt.fruit) {
    EXPECT_GE(l.visible_fraction, 0);
    EXPECT_LE(l.visible_fraction, 1);
    EXPECT_EQ(l.ignore, l.visible_pixels < LabelOptions{}.min_visible_pixels);
    if (l.visible_pixels == 0) continue;
    int x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1, count = 0;
    for (int v = 0; v < frame.height(); ++v) {
      for (int u = 0; u < frame.width(); ++u) {
        if (frame.geom_id[v * frame.width() + u] != l.geom_id) continue;
        ++count;
        x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u + 1),
        y1 = std::max(y1, v + 1);
      }
    }
    EXPECT_EQ(count, l.visible_pixels);
    EXPECT_EQ(l.box, (Box{1.0 * x0, 1.0 * y0, 1.0 * x1, 1.0 * y1}));
    EXPECT_GT(l.distance, 0.3);
    ++checked;
  }
  EXPECT_GE(checked, 2) << "the spawn view should show several fruit";
}

// One fruit 1 m in front of a camera looking along +x; optionally a leaf (box) half covering it,
// and a second fruit lying on the ground.
std::string TestScene(bool leaf) {
  std::string xml = R"(<mujoco>
  <visual><quality offsamples="0" numslices="12" numstacks="6"/><map znear="0.02" zfar="20"/></visual>
  <worldbody>
    <light directional="true" dir="0 0 -1"/>
    <camera name="cam" pos="0 0 1" xyaxes="0 -1 0 0 0 1" fovy="40"/>
    <camera name="wide" pos="0 0 0.5" xyaxes="0 -1 0 0 0 1" fovy="60"/>
    <geom name="ground" type="plane" size="5 5 0.1"/>
    <body name="apple" pos="1 0 1"><freejoint/><geom name="apple" type="sphere" size="0.04" group="2"/></body>
    <body name="fallen" pos="1.2 0.1 0.04"><freejoint/><geom name="fallen" type="sphere" size="0.04" group="2"/></body>
)";
  if (leaf)
    xml +=
        R"(    <geom name="leaf" type="box" pos="0.8 -0.03 1" size="0.002 0.03 0.05" contype="0" conaffinity="0"/>
)";
  return xml + "  </worldbody>\n</mujoco>\n";
}

SceneInfo TestInfo() {
  SceneInfo info;
  FruitInfo apple;
  apple.body = apple.geom = "apple";
  apple.radius = 0.04;
  apple.position = Eigen::Vector3d(1, 0, 1);
  FruitInfo fallen = apple;
  fallen.body = fallen.geom = "fallen";
  fallen.position = Eigen::Vector3d(1.2, 0.1, 0.04);
  fallen.on_ground = true;
  info.fruit = {apple, fallen};
  return info;
}

TEST(LabelTest, VisibleFractionDropsWhenALeafIsInFront) {
  const SceneInfo info = TestInfo();
  double fraction[2] = {0, 0};
  int visible[2] = {0, 0}, unoccluded[2] = {0, 0};
  sim::RendererOptions options = Small();
  for (int with_leaf = 0; with_leaf < 2; ++with_leaf) {
    const sim::WorldModel model =
        sim::WorldModel::FromXmlString(TestScene(with_leaf), "label test");
    sim::WorldState state(model);
    mj_forward(state.mj_model(), state.mj_data());
    sim::Renderer renderer(model, options);
    const sim::Frame frame =
        renderer.Render(state, sim::CameraSpec::Named("cam"), sim::kSegmentation);
    const GroundTruth gt = Label(frame, info, state);
    ASSERT_GE(gt.fruit.size(), 1u);
    ASSERT_EQ(gt.fruit[0].fruit, 0);
    fraction[with_leaf] = gt.fruit[0].visible_fraction;
    visible[with_leaf] = gt.fruit[0].visible_pixels;
    unoccluded[with_leaf] = gt.fruit[0].unoccluded_pixels;
  }
  // Unoccluded, the tessellated sphere and the analytic disc of equal area agree to within the
  // pixels along the rim (~ 10 % for a fruit this size).
  EXPECT_EQ(unoccluded[0], unoccluded[1]);
  EXPECT_GT(unoccluded[0], 100);
  EXPECT_NEAR(visible[0], unoccluded[0], 0.1 * unoccluded[0]);
  EXPECT_GT(fraction[0], 0.9);
  // The leaf covers about half of the fruit.
  EXPECT_LT(fraction[1], 0.75);
  EXPECT_GT(fraction[1], 0.2);
  EXPECT_LT(visible[1], visible[0]);
}

TEST(LabelTest, FruitOnTheGroundIsFlagged) {
  const SceneInfo info = TestInfo();
  const sim::WorldModel model = sim::WorldModel::FromXmlString(TestScene(false), "label test");
  sim::WorldState state(model);
  mj_forward(state.mj_model(), state.mj_data());
  sim::Renderer renderer(model, Small());
  const sim::Frame frame =
      renderer.Render(state, sim::CameraSpec::Named("wide"), sim::kSegmentation);
  const GroundTruth gt = Label(frame, info, state);
  ASSERT_EQ(gt.fruit.size(), 2u);
  EXPECT_FALSE(gt.fruit[0].on_ground);
  EXPECT_TRUE(gt.fruit[1].on_ground);
  EXPECT_GT(gt.fruit[1].visible_pixels, 0);
  // mjvGLCamera holds floats: micrometres of rounding.
  EXPECT_NEAR(gt.fruit[0].distance, std::hypot(1.0, 0.5), 1e-5);
}

}  // namespace
}  // namespace ffd::scenes

namespace ffd::scenes {
namespace {

// Two views of a harvest-preset scene through Labeler and CocoBuilder: the file is consistent.
TEST(DatasetTest, RenderedCocoIsConsistentWithItsMasks) {
  const DatasetPreset& preset = FindDatasetPreset("harvest");
  const SceneSpec spec = PresetSpec(preset);
  const std::uint64_t seed = DatasetSceneSeed("val", 0);
  EXPECT_TRUE(kValSeeds.Contains(seed));
  const SceneBundle bundle = Generate(spec, seed);
  const sim::WorldModel model = Compile(bundle);
  sim::WorldState state(model);
  sim::RendererOptions options = Small();
  sim::Renderer renderer(model, options);
  const Labeler labeler(model, bundle.info);
  CocoBuilder coco;
  int annotated = 0;
  for (int view = 0; view < 2; ++view) {
    const Viewpoint v = DatasetViewpoint(bundle.info, preset, seed, view);
    SetVehiclePose(model, &state, v.position, v.yaw, v.pitch);
    const sim::Frame frame =
        renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kSegmentation);
    const GroundTruth gt = labeler.Label(frame, state);
    annotated += static_cast<int>(std::count_if(
        gt.fruit.begin(), gt.fruit.end(), [](const auto& l) { return l.visible_pixels > 0; }));
    coco.AddImage({}, gt);
  }
  EXPECT_GT(annotated, 0);
  EXPECT_EQ(coco.num_annotations(), annotated);
  const auto problems = CheckCoco(coco.json());
  EXPECT_TRUE(problems.empty()) << problems.front();
  // Hiding the fruit group leaves no fruit pixel (the base image of scene synthesis).
  renderer.SetGeomGroupVisible(bundle.info.fruit_geom_group, false);
  const sim::Frame base =
      renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kSegmentation);
  EXPECT_EQ(labeler.Label(base, state).CountUsable(), 0);
  for (const int g : base.geom_id)
    EXPECT_TRUE(g < 0 || model.mj()->geom_group[g] != bundle.info.fruit_geom_group);
}

}  // namespace
}  // namespace ffd::scenes
