#include <gtest/gtest.h>

#include <set>

#include "scenes/registry.h"
#include "scenes/seeds.h"
#include "sim/world_state.h"

namespace ffd::scenes {
namespace {

class GenerateTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GenerateTest, SameSeedGivesByteIdenticalMjcfAndAssets) {
  const SceneSpec spec = DefaultSpec(GetParam());
  const SceneBundle a = Generate(spec, 7), b = Generate(spec, 7);
  EXPECT_EQ(a.mjcf, b.mjcf);
  EXPECT_EQ(a.assets, b.assets);
}

TEST_P(GenerateTest, DifferentSeedsGiveDifferentScenes) {
  const SceneSpec spec = DefaultSpec(GetParam());
  EXPECT_NE(Generate(spec, 1).mjcf, Generate(spec, 2).mjcf);
}

TEST_P(GenerateTest, CompilesAndSceneInfoMatchesTheModel) {
  const SceneBundle bundle = Generate(DefaultSpec(GetParam()), 3);
  const sim::WorldModel model = Compile(bundle);
  const SceneInfo& info = bundle.info;
  ASSERT_FALSE(info.fruit.empty());
  EXPECT_FALSE(info.structure.empty());
  EXPECT_FALSE(info.bins.empty());
  EXPECT_FALSE(info.spawn.empty());
  EXPECT_FALSE(info.faces.empty());
  std::set<std::string> welds;
  for (const auto& w : model.breakable_welds()) welds.insert(w.name);
  int pickable_hanging = 0;
  for (const FruitInfo& f : info.fruit) {
    const int g = model.GeomId(f.geom);
    EXPECT_EQ(model.mj()->geom_group[g], info.fruit_geom_group);
    EXPECT_NEAR(model.mj()->geom_size[3 * g], f.radius, 1e-5);
    if (f.pickable) {
      const int body = model.BodyId(f.body);
      EXPECT_NEAR(model.mj()->body_mass[body], f.mass, 1e-4);
    }
    if (!f.stem_weld.empty()) {
      EXPECT_TRUE(welds.count(f.stem_weld)) << f.stem_weld;
      ++pickable_hanging;
    }
    if (f.on_ground) {
      EXPECT_TRUE(f.stem_weld.empty());
    }
  }
  EXPECT_EQ(pickable_hanging, static_cast<int>(welds.size()));
  EXPECT_LE(pickable_hanging, DefaultSpec(GetParam()).fruit.max_pickable);
  for (const StaticShape& s : info.structure) EXPECT_NO_THROW(model.GeomId(s.geom));
  // Only fruit geoms are in the fruit group (fruit-free base images hide that group).
  int in_group = 0;
  for (int g = 0; g < model.mj()->ngeom; ++g)
    in_group += model.mj()->geom_group[g] == info.fruit_geom_group;
  EXPECT_EQ(in_group, static_cast<int>(info.fruit.size()));
}

TEST_P(GenerateTest, FruitOnTheGroundIsFlaggedAndStaysThere) {
  SceneSpec spec = DefaultSpec(GetParam());
  spec.distractors.fallen_fruit_per_plant = 1;
  const SceneBundle bundle = Generate(spec, 4);
  const sim::WorldModel model = Compile(bundle);
  sim::WorldState state(model);
  int on_ground = 0;
  for (int i = 0; i < 250; ++i) sim::Step(model, &state);
  for (const FruitInfo& f : bundle.info.fruit) {
    if (!f.on_ground) continue;
    ++on_ground;
    EXPECT_NEAR(f.position.z(), f.radius, 1e-4);
    const double z = state.mj_data()->xpos[3 * model.BodyId(f.body) + 2];
    EXPECT_NEAR(z, f.radius, 3e-3) << f.body << " should rest on the ground";
  }
  EXPECT_GT(on_ground, 0);
  EXPECT_FALSE(state.health().Diverged());
}

INSTANTIATE_TEST_SUITE_P(AllTypes, GenerateTest, ::testing::Values("farm", "orchard"));

TEST(SeedsTest, DerivationIsStableAndRangesAreDisjoint) {
  EXPECT_EQ(DeriveSeed(1, "leaves", 0), DeriveSeed(1, "leaves", 0));
  EXPECT_NE(DeriveSeed(1, "leaves", 0), DeriveSeed(1, "fruit", 0));
  EXPECT_NE(DeriveSeed(1, "leaves", 0), DeriveSeed(1, "leaves", 1));
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);  // reference value of SplitMix64
  const SeedRange ranges[] = {kEvaluationSeeds, kTrainSeeds, kValSeeds, kTestSeeds};
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j)
      EXPECT_TRUE(ranges[i].end <= ranges[j].begin || ranges[j].end <= ranges[i].begin);
  }
  EXPECT_THROW(DatasetSeeds("dev"), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::scenes
