// The episode runner's scene-side pieces without running an episode: the fruit attachment check
// (fails on planted cheats), the planner obstacles, the scan and config validation.
#include <gtest/gtest.h>

#include <string>

#include "eval/runner/episode.h"
#include "eval/runner/episode_setup.h"
#include "scenes/registry.h"

namespace ffd::eval {
namespace {

scenes::SceneBundle SmallOrchard(std::uint64_t seed) {
  scenes::SceneSpec spec = scenes::DefaultSpec("orchard");
  for (const char* o : {"orchard.rows=1", "orchard.trees_per_row=1", "orchard.background_trees=0",
                        "fruit.max_pickable=10"}) {
    scenes::ApplyOverride(&spec, o);
  }
  return scenes::Generate(spec, seed);
}

// Inserts `xml` right after the first occurrence of `tag` in the bundle's MJCF.
sim::WorldModel CompileWith(scenes::SceneBundle bundle, const std::string& tag,
                            const std::string& xml) {
  const size_t at = bundle.mjcf.find(tag);
  EXPECT_NE(at, std::string::npos) << tag;
  bundle.mjcf.insert(at + tag.size(), xml);
  return scenes::Compile(bundle);
}

TEST(FruitAttachmentTest, AGeneratedSceneHoldsFruitOnlyByTheirStems) {
  const scenes::SceneBundle bundle = SmallOrchard(7);
  EXPECT_TRUE(FindFruitAttachments(scenes::Compile(bundle), bundle.info).empty());
}

TEST(FruitAttachmentTest, FailsWhenAFruitIsWeldedToTheGripper) {
  const scenes::SceneBundle bundle = SmallOrchard(7);
  std::string fruit;
  for (const auto& f : bundle.info.fruit) {
    if (!f.stem_weld.empty()) fruit = f.body;
  }
  ASSERT_FALSE(fruit.empty());
  const sim::WorldModel cheat = CompileWith(
      bundle, "<equality>", "<weld name=\"cheat\" body1=\"" + fruit + "\" body2=\"hand\"/>");
  const std::vector<std::string> v = FindFruitAttachments(cheat, bundle.info);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("'cheat'"), std::string::npos) << v[0];
  EXPECT_NE(v[0].find("'hand'"), std::string::npos) << v[0];
}

TEST(FruitAttachmentTest, FailsOnAMocapBody) {
  const scenes::SceneBundle bundle = SmallOrchard(7);
  const sim::WorldModel cheat =
      CompileWith(bundle, "<worldbody>", "<body name=\"puppeteer\" mocap=\"true\" pos=\"0 0 3\"/>");
  const std::vector<std::string> v = FindFruitAttachments(cheat, bundle.info);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("mocap"), std::string::npos) << v[0];
}

TEST(EpisodeSetupTest, ObstaclesAreTheStaticStructureWithoutTheGround) {
  const scenes::SceneBundle bundle = SmallOrchard(7);
  const auto obstacles = StaticObstaclesFromScene(bundle.info);
  int trunks = 0, bins = 0, crowns = 0;
  for (const auto& o : obstacles) {
    const int n = static_cast<int>(bundle.info.structure.size());
    const std::string& role =
        o.id < n ? bundle.info.structure.at(o.id).role : bundle.info.foliage.at(o.id - n).role;
    EXPECT_EQ(o.foliage, o.id >= n);
    crowns +=
        o.foliage && role == "canopy" && o.shape == controller::StaticObstacle::Shape::kEllipsoid;
    EXPECT_NE(role, "ground");
    trunks += role == "trunk";
    bins += role == "bin";
  }
  EXPECT_EQ(trunks, 1);
  EXPECT_EQ(bins, 5);    // the floor and four walls of the collection bin
  EXPECT_EQ(crowns, 4);  // the one tree's main lobe and three side lobes
  // All but the ground plane, and the foliage.
  EXPECT_EQ(obstacles.size() + 1, bundle.info.structure.size() + bundle.info.foliage.size());
}

TEST(EpisodeSetupTest, ScanLooksAtTheFaceFromTheSpawnPose) {
  const scenes::SceneBundle bundle = SmallOrchard(7);
  const auto scan = ScanForScene(bundle.info, 0);
  ASSERT_GE(scan.size(), 3u);
  EXPECT_LT((scan[0].position - bundle.info.spawn[0].position).norm(), 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(scan[k].yaw, bundle.info.spawn[0].yaw);
}

TEST(EpisodeSetupTest, ControllerOverridesReachTheMission) {
  const scenes::SceneBundle bundle = SmallOrchard(7);
  const scenes::SceneSpec spec = scenes::DefaultSpec("orchard");
  EpisodeConfig config;
  const auto defaults = ControllerConfigForScene(bundle.info, spec, config);
  config.controller.pull_timeout = 2.5;
  config.controller.max_pull_force = 7;
  const auto c = ControllerConfigForScene(bundle.info, spec, config);
  EXPECT_NE(defaults.mission.pull_timeout, 2.5);
  EXPECT_EQ(c.mission.pull_timeout, 2.5);
  EXPECT_EQ(c.mission.max_pull_force, 7);
}

TEST(EpisodeConfigTest, BadValuesNameTheFieldAndValue) {
  EpisodeConfig config;
  config.targets = 0;
  try {
    RunEpisode(config);
    FAIL() << "targets = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "targets: 0 is out of range; valid: >= 1");
  }
  config = EpisodeConfig();
  config.spawn = 1000;
  EXPECT_THROW(RunEpisode(config), std::invalid_argument);
  config = EpisodeConfig();
  config.ground_truth_every = -1;
  EXPECT_THROW(RunEpisode(config), std::invalid_argument);
  config = EpisodeConfig();
  config.video = true;
  EXPECT_THROW(RunEpisode(config), std::invalid_argument);  // a video needs an output folder
}

}  // namespace
}  // namespace ffd::eval
