#include <gtest/gtest.h>

#include "scenes/registry.h"
#include "sim/world_state.h"

namespace ffd::scenes {
namespace {

// A generated orchard; the first pickable hanging fruit and its stem.
struct StemFixture : ::testing::Test {
  SceneBundle bundle = [] {
    SceneSpec spec = DefaultSpec("orchard");
    spec.orchard.rows = 1;
    spec.orchard.trees_per_row = 1;
    spec.fruit.stem_break_force = 6;
    return Generate(spec, 11);
  }();
  sim::WorldModel model = Compile(bundle);
  int fruit = -1, body = -1, weld = -1;
  void SetUp() override {
    for (size_t i = 0; i < bundle.info.fruit.size() && fruit < 0; ++i) {
      if (!bundle.info.fruit[i].stem_weld.empty()) fruit = static_cast<int>(i);
    }
    ASSERT_GE(fruit, 0);
    body = model.BodyId(bundle.info.fruit[fruit].body);
    for (size_t i = 0; i < model.breakable_welds().size(); ++i) {
      if (model.breakable_welds()[i].name == bundle.info.fruit[fruit].stem_weld)
        weld = static_cast<int>(i);
    }
    ASSERT_GE(weld, 0);
    EXPECT_DOUBLE_EQ(model.breakable_welds()[weld].max_force, 6);
  }
  // Steps `seconds` with an extra world force on the fruit (N).
  void Run(sim::WorldState* state, const Eigen::Vector3d& force, double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / model.timestep()); ++i) {
      for (int k = 0; k < 3; ++k) state->mj_data()->xfrc_applied[6 * body + k] = force[k];
      sim::Step(model, state);
    }
  }
  Eigen::Vector3d Position(const sim::WorldState& state) const {
    return Eigen::Vector3d(state.mj_data()->xpos + 3 * body);
  }
};

TEST_F(StemFixture, StemHoldsFruitAgainstGravity) {
  sim::WorldState state(model);
  Run(&state, Eigen::Vector3d::Zero(), 1.0);
  EXPECT_FALSE(state.welds()[weld].released);
  // Weld softness lets it sag a little; 3 mm is far below a fruit radius.
  EXPECT_LT((Position(state) - bundle.info.fruit[fruit].position).norm(), 3e-3);
  EXPECT_GT(state.welds()[weld].peak_force, 0.5 * bundle.info.fruit[fruit].mass * 9.81);
}

TEST_F(StemFixture, StemHoldsBelowThresholdAndReleasesAbove) {
  sim::WorldState gentle(model);
  Run(&gentle, Eigen::Vector3d(3, 0, 0), 0.5);  // 3 N sideways: below 6 N
  EXPECT_FALSE(gentle.welds()[weld].released);
  sim::WorldState hard(model);
  Run(&hard, Eigen::Vector3d(12, 0, 0), 0.5);  // 12 N: twice the threshold
  EXPECT_TRUE(hard.welds()[weld].released);
  EXPECT_GT(hard.welds()[weld].release_time, 0);
  // Released, the fruit moves away (pulled, then falling).
  EXPECT_GT((Position(hard) - bundle.info.fruit[fruit].position).norm(), 0.05);
}

}  // namespace
}  // namespace ffd::scenes
