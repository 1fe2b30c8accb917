#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ffd::scenes
