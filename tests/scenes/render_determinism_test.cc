#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "scenes/registry.h"
#include "scenes/viewpoints.h"
#include "sim/renderer.h"

namespace ffd::scenes {
namespace {

std::vector<std::uint8_t> RenderSpawnView(const std::string& type, std::uint64_t seed) {
  const SceneBundle bundle = Generate(DefaultSpec(type), seed);
  const sim::WorldModel model = Compile(bundle);
  sim::WorldState state(model);
  SetVehiclePose(model, &state, bundle.info.spawn.front().position, bundle.info.spawn.front().yaw,
                 0);
  sim::RendererOptions options;
  options.width = 96;
  options.height = 80;
  sim::Renderer renderer(model, options);
  return renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kRgb).rgb;
}

class RenderDeterminismTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderDeterminismTest, SameSeedRendersIdenticallyOtherSeedsDiffer) {
  const auto a = RenderSpawnView(GetParam(), 21);
  const auto b = RenderSpawnView(GetParam(), 21);
  const auto c = RenderSpawnView(GetParam(), 22);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, RenderDeterminismTest, ::testing::Values("farm", "orchard"));

// Episodes start and end beside running ones: renderers created and destroyed on one thread while
// another renders must neither crash the software renderer (Mesa 22.3's llvmpipe did, in
// lp_scene_is_resource_referenced; the turns in sim/renderer.cc) nor change a pixel.
TEST(ConcurrentRenderTest, RendersAsAloneWhileOtherRenderersComeAndGo) {
  std::atomic<bool> started{false}, done{false};
  std::atomic<int> rendered{0}, differing{0};
  std::thread renderer_thread([&] {
    const SceneBundle bundle = Generate(DefaultSpec("orchard"), 3);
    const sim::WorldModel model = Compile(bundle);
    sim::WorldState state(model);
    SetVehiclePose(model, &state, bundle.info.spawn.front().position, bundle.info.spawn.front().yaw,
                   0);
    sim::Renderer renderer(model, {});
    const sim::CameraSpec onboard = sim::CameraSpec::Named("onboard");
    const sim::Frame alone = renderer.Render(state, onboard, sim::kRgb | sim::kDepth);
    started = true;
    sim::Frame frame;
    while (!done) {
      renderer.Render(state, onboard, sim::kRgb | sim::kDepth, &frame);
      ++rendered;
      if (frame.rgb != alone.rgb || frame.depth != alone.depth) ++differing;
    }
  });
  while (!started) std::this_thread::yield();
  const SceneBundle farm = Generate(DefaultSpec("farm"), 4);
  const sim::WorldModel model = Compile(farm);
  const sim::WorldState state(model);
  for (int k = 0; k < 30; ++k) {
    sim::Renderer renderer(model, {});
    EXPECT_FALSE(renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kRgb).rgb.empty());
  }
  done = true;
  renderer_thread.join();
  EXPECT_GT(rendered.load(), 0);
  EXPECT_EQ(differing.load(), 0) << "of " << rendered.load() << " concurrent renders";
}

}  // namespace
}  // namespace ffd::scenes
