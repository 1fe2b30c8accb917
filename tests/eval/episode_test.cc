// Whole episodes: a small orchard (one tree), the oracle detector, the controller flying the
// vehicle in MuJoCo by its rotor thrusts only, the camera at 30 Hz through OSMesa. Each case runs
// in its own process (the renderer's GL context is per process).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "eval/episode.h"

namespace ffd::eval {
namespace {

// A seed whose small orchard the oracle picks from (not tuned on: the first one tried).
constexpr std::uint64_t kPickSeed = 1;

EpisodeConfig SmallOrchardEpisode(std::uint64_t seed) {
  EpisodeConfig c;
  c.scene = "orchard";
  c.scene_overrides = {"orchard.rows=1", "orchard.trees_per_row=1", "orchard.background_trees=0",
                       "fruit.max_pickable=20"};
  c.seed = seed;
  c.detector.name = "oracle";
  c.targets = 1;
  c.time_limit = 60;
  return c;
}

std::string TempDir(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("ffdtb_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

int CountLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

TEST(EpisodeTest, PicksOneFruitWithTheOracleAndDropsItInTheBin) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.out_dir = TempDir("pick");
  const EpisodeResult r = RunEpisode(c);
  for (const AttemptRecord& a : r.attempts) {
    std::cout << "attempt " << a.index << ": " << a.outcome << ", fruit " << a.fruit
              << ", stem released " << a.stem_released << ", picked " << a.picked << ", in bin "
              << a.in_bin << "\n";
  }
  std::cout << r.sim_time << " s simulated in " << r.wall_time << " s\n";
  EXPECT_TRUE(r.attachment_violations.empty());
  EXPECT_FALSE(r.health.Diverged());
  EXPECT_EQ(r.end, EpisodeEnd::kTargetsDone);
  ASSERT_EQ(r.attempts.size(), 1u);
  const AttemptRecord& a = r.attempts[0];
  EXPECT_EQ(a.outcome, controller::Outcome::kSuccess);
  EXPECT_TRUE(a.fruit_pickable);
  // Identity, not accuracy: within half the judge's 10 cm association radius of the fruit as
  // generated (fruit move on their stems; the frozen target of 51 fresh-seed oracle successes was
  // 17-18 mm from it in the median, up to 52 mm).
  EXPECT_LT(a.target_error, 0.05) << "the tracked fruit is the one judged";
  EXPECT_TRUE(a.stem_released);
  EXPECT_TRUE(a.picked) << "detached and held between both pads for 2 s";
  EXPECT_TRUE(a.success) << "at rest inside the bin";
  // 30 Hz exactly: one frame per 1/30 s of simulated time.
  EXPECT_NEAR(r.frames, r.sim_time * 30, 1.0);
  EXPECT_EQ(CountLines(c.out_dir + "/frames.jsonl"), r.frames);
  EXPECT_EQ(CountLines(c.out_dir + "/attempts.jsonl"), 1);
  EXPECT_TRUE(std::filesystem::exists(c.out_dir + "/episode.json"));
  std::filesystem::remove_all(c.out_dir);
}

TEST(EpisodeTest, SameConfigAndSeedGiveTheSameEpisode) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.time_limit = 12;  // into the approach: detections, tracking, planning and flight
  const EpisodeResult a = RunEpisode(c), b = RunEpisode(c);
  EXPECT_EQ(a.physics_steps, b.physics_steps);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.final_position, b.final_position) << "bit-identical physics";
  ASSERT_EQ(a.attempts.size(), b.attempts.size());
  for (size_t i = 0; i < a.attempts.size(); ++i) {
    EXPECT_EQ(a.attempts[i].outcome, b.attempts[i].outcome);
    EXPECT_EQ(a.attempts[i].target, b.attempts[i].target);
    EXPECT_EQ(a.attempts[i].end_time, b.attempts[i].end_time);
  }
  // A different seed is a different scene and different odometry errors.
  c.seed = kPickSeed + 1;
  EXPECT_NE(RunEpisode(c).final_position, a.final_position);
}

}  // namespace
}  // namespace ffd::eval
