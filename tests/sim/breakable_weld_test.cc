#include <gtest/gtest.h>

#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::sim {
namespace {

// A 0.2 kg fruit welded to the world by a stem that breaks above 5 N.
constexpr const char* kStemXml = R"(
<mujoco>
  <worldbody>
    <body name="fruit" pos="0 0 1">
      <freejoint/>
      <geom type="sphere" size="0.04" mass="0.2"/>
    </body>
  </worldbody>
  <equality>
    <weld name="stem" body1="fruit"/>
  </equality>
  <custom>
    <numeric name="breakable:stem" data="5"/>
  </custom>
</mujoco>)";

double Pull(const WorldModel& model, WorldState* state, double force_z, double seconds) {
  const int fruit = model.BodyId("fruit");
  for (int i = 0; i < static_cast<int>(seconds / model.timestep()); ++i) {
    state->mj_data()->xfrc_applied[6 * fruit + 2] = force_z;
    Step(model, state);
  }
  return state->mj_data()->qpos[2];
}

TEST(BreakableWeldTest, DeclaredInMjcf) {
  const WorldModel model = WorldModel::FromXmlString(kStemXml);
  ASSERT_EQ(model.breakable_welds().size(), 1u);
  EXPECT_EQ(model.breakable_welds()[0].name, "stem");
  EXPECT_DOUBLE_EQ(model.breakable_welds()[0].max_force, 5.0);
}

TEST(BreakableWeldTest, HoldsBelowThreshold) {
  const WorldModel model = WorldModel::FromXmlString(kStemXml);
  WorldState state(model);
  // Gravity (1.96 N) plus 2.5 N downward: 4.5 N through the stem, below 5 N.
  const double z = Pull(model, &state, -2.5, 1.0);
  EXPECT_FALSE(state.welds()[0].released);
  EXPECT_NEAR(z, 1.0, 2e-3);
  EXPECT_NEAR(state.welds()[0].last_force, 0.2 * 9.81 + 2.5, 0.1);
  EXPECT_FALSE(state.health().Diverged());
}

TEST(BreakableWeldTest, ReleasesAboveThresholdAndRecordsTheTime) {
  const WorldModel model = WorldModel::FromXmlString(kStemXml);
  WorldState state(model);
  Pull(model, &state, 0.0, 0.5);  // hangs for 0.5 s under gravity alone
  ASSERT_FALSE(state.welds()[0].released);
  const double z = Pull(model, &state, -4.0, 0.5);  // 1.96 + 4 N > 5 N
  ASSERT_TRUE(state.welds()[0].released);
  EXPECT_NEAR(state.welds()[0].release_time, 0.5, 0.02);
  EXPECT_GT(state.welds()[0].peak_force, 5.0);
  EXPECT_LT(z, 0.5) << "released fruit falls";
}

TEST(BreakableWeldTest, ReleaseIsPerEpisodeAndResetRestoresIt) {
  const WorldModel model = WorldModel::FromXmlString(kStemXml);
  WorldState broken(model), intact(model);
  Pull(model, &broken, -10.0, 0.1);
  Pull(model, &intact, 0.0, 0.1);
  EXPECT_TRUE(broken.welds()[0].released);
  EXPECT_FALSE(intact.welds()[0].released) << "another episode's release must not leak";
  broken.Reset();
  EXPECT_FALSE(broken.welds()[0].released);
  EXPECT_NEAR(Pull(model, &broken, 0.0, 0.5), 1.0, 2e-3);
}

TEST(BreakableWeldTest, NumericNamingNoConstraintIsAnError) {
  EXPECT_THROW(WorldModel::FromXmlString(
                   R"(<mujoco><worldbody><body name="b"><freejoint/><geom size="0.1"/></body>
      </worldbody><custom><numeric name="breakable:nothing" data="5"/></custom></mujoco>)"),
               ModelError);
}

}  // namespace
}  // namespace ffd::sim
