#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::sim {
namespace {

constexpr const char* kBallXml = R"(
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="ball" pos="0 0 1">
      <freejoint/>
      <geom name="ball" type="sphere" size="0.1" mass="1"/>
    </body>
  </worldbody>
</mujoco>)";

TEST(WorldModelTest, PhysicsRateDefaultsTo500Hz) {
  const WorldModel model = WorldModel::FromXmlString(kBallXml);
  EXPECT_DOUBLE_EQ(model.timestep(), 1.0 / 500);
  const WorldModel slow = WorldModel::FromXmlString(kBallXml, "ball", {}, LoadOptions{100});
  EXPECT_DOUBLE_EQ(slow.timestep(), 0.01);
}

TEST(WorldModelTest, MissingFileNamesThePath) {
  try {
    WorldModel::FromFile("/nonexistent/scene.xml");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.xml"), std::string::npos) << e.what();
  }
}

TEST(WorldModelTest, InvalidMjcfGivesMujocosMessageAndTheName) {
  try {
    WorldModel::FromXmlString(
        "<mujoco><worldbody><geom type='sphere' size='-1' bogus='1'/></worldbody></mujoco>",
        "broken.xml");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("broken.xml"), std::string::npos) << message;
    EXPECT_NE(message.find("bogus"), std::string::npos)
        << "MuJoCo's own message should be kept: " << message;
  }
}

TEST(WorldModelTest, UnknownNameIsAnErrorNamingIt) {
  const WorldModel model = WorldModel::FromXmlString(kBallXml, "ball.xml");
  EXPECT_EQ(model.BodyId("ball"), 1);
  try {
    model.BodyId("apple");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'apple'"), std::string::npos);
  }
}

TEST(WorldStateTest, BallFallsUnderGravityAsIntegrated) {
  const WorldModel model = WorldModel::FromXmlString(kBallXml);
  WorldState state(model);
  const int steps = 100;  // 0.2 s, the ball stays in the air
  for (int i = 0; i < steps; ++i) Step(model, &state);
  const double t = steps * model.timestep();
  // Semi-implicit Euler: z = z0 - g dt^2 n(n+1)/2, within 1 mm of the analytic 0.5 g t^2.
  EXPECT_NEAR(state.mj_data()->qpos[2], 1.0 - 0.5 * 9.81 * t * t, 2e-3);
  EXPECT_NEAR(state.time(), t, 1e-12);
  EXPECT_FALSE(state.health().Diverged());
}

TEST(WorldStateTest, StatesFromOneModelOnThreadsAreIndependentAndDeterministic) {
  const WorldModel model = WorldModel::FromXmlString(kBallXml);
  auto run = [&model](double push, double* z_out) {
    WorldState state(model);
    state.mj_data()->qvel[0] = push;
    for (int i = 0; i < 500; ++i) Step(model, &state);
    *z_out = state.mj_data()->qpos[0];
  };
  double a = 0, b = 0, c = 0;
  std::thread t1(run, 1.0, &a), t2(run, 2.0, &b), t3(run, 1.0, &c);
  t1.join();
  t2.join();
  t3.join();
  EXPECT_EQ(a, c);  // same inputs, bit-identical result
  EXPECT_NE(a, b);
}

TEST(WorldStateTest, NanStateIsCountedNotThrown) {
  const WorldModel model = WorldModel::FromXmlString(kBallXml);
  WorldState state(model);
  state.mj_data()->qvel[2] = std::nan("");
  EXPECT_NO_THROW(Step(model, &state));
  EXPECT_TRUE(state.health().Diverged());
  state.Reset();
  EXPECT_FALSE(state.health().Diverged());
}

TEST(WorldStateTest, WrongNumberOfCommandsIsAnError) {
  const WorldModel model = WorldModel::FromXmlString(kBallXml);
  WorldState state(model);
  EXPECT_THROW(Step(model, &state, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::sim
