// Whole episodes: a small orchard (one tree), the oracle detector, the controller flying the
// vehicle in MuJoCo by its rotor thrusts only, the camera at 30 Hz through OSMesa. Each case runs
// in its own process (the renderer's GL context is per process).
#include <gtest/gtest.h>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "eval/runner/episode.h"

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
  c.grasp_trace = true;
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
  EXPECT_TRUE(a.held) << "a hold by both pads began in this attempt";
  EXPECT_FALSE(a.knocked_off);
  EXPECT_TRUE(a.picked) << "detached and held between both pads for 2 s";
  EXPECT_TRUE(a.success) << "at rest inside the bin";
  // 30 Hz exactly: one frame per 1/30 s of simulated time.
  EXPECT_NEAR(r.frames, r.sim_time * 30, 1.0);
  // A line per frame whose boxes reached the controller: all but those dropped and the last one
  // when it was still in flight at the end.
  const int lines = CountLines(c.out_dir + "/frames.jsonl");
  EXPECT_LE(lines, r.frames - r.frames_dropped);
  EXPECT_GE(lines, r.frames - r.frames_dropped - 1);
  {
    std::ifstream in(c.out_dir + "/frames.jsonl");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"status\":\"accepted\""), std::string::npos)
        << "boxes record what the controller made of them";
    EXPECT_NE(text.find("\"delivered\""), std::string::npos);
  }
  EXPECT_EQ(CountLines(c.out_dir + "/attempts.jsonl"), 1);
  EXPECT_TRUE(std::filesystem::exists(c.out_dir + "/episode.json"));
  {
    // grasp.jsonl: through the pull both pads press on the judged fruit, held between them.
    std::ifstream in(c.out_dir + "/grasp.jsonl");
    int pulling = 0, held = 0;
    for (std::string text; std::getline(in, text);) {
      const nlohmann::json line = nlohmann::json::parse(text);
      if (line.at("phase") != "pull") continue;
      ++pulling;
      const nlohmann::json& f = line.at("pad_force");
      held += line.at("fruit") == a.fruit && f[0].get<double>() > 0.3 && f[1].get<double>() > 0.3 &&
              Eigen::Vector3d(line["fruit_in_hand"][0], line["fruit_in_hand"][1],
                              line["fruit_in_hand"][2])
                      .norm() < 0.03;
    }
    EXPECT_GT(pulling, 10) << "a line every 10 ms of the pull";
    EXPECT_EQ(held, pulling);
  }
  std::filesystem::remove_all(c.out_dir);
}

// A fault planted mid-attempt (a NaN velocity, as a diverging solver leaves) ends the episode;
// the open attempt is a sim_fault, never judged on the state MuJoCo reset.
TEST(EpisodeTest, AFaultMidAttemptEndsTheEpisodeWithASimFault) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.out_dir = TempDir("fault");
  double opened = -1, planted = -1;
  EpisodeCallbacks callbacks;
  callbacks.step = [&](const EpisodeStep& s) {
    if (s.attempt_open && opened < 0) opened = s.time;
    if (opened >= 0 && planted < 0 && s.time >= opened + 1.0) {
      planted = s.time;
      s.state->mj_data()->qvel[0] = std::nan("");
    }
  };
  const EpisodeResult r = RunEpisode(c, &callbacks);
  std::cout << "attempt opened at " << opened << " s, fault planted at " << planted
            << " s, episode ended at " << r.sim_time << " s\n";
  ASSERT_GE(planted, 0) << "an attempt was under way for a second";
  EXPECT_EQ(r.end, EpisodeEnd::kDiverged);
  EXPECT_GT(r.health.bad_state_steps, 0);
  // It ends where it was last healthy (the fault shows one step after the plant), not at the
  // time of the state MuJoCo reset.
  EXPECT_NEAR(r.sim_time, planted, 0.005) << "the episode ends at the fault";
  ASSERT_EQ(r.attempts.size(), 1u);
  EXPECT_EQ(r.attempts[0].outcome, controller::Outcome::kSimFault);
  EXPECT_NEAR(r.attempts[0].end_time, r.sim_time, 1e-9);
  EXPECT_FALSE(r.attempts[0].success);
  EXPECT_FALSE(r.attempts[0].picked);
  EXPECT_EQ(r.outcome_counts[controller::Outcome::kSimFault], 1);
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

// Two episodes stepped in turn on one thread (two renderers, two GL contexts), as a batched
// driver steps them, give what each gives alone: they share no state.
TEST(EpisodeTest, InterleavedEpisodesGiveWhatEachGivesAlone) {
  std::vector<EpisodeConfig> configs = {SmallOrchardEpisode(kPickSeed),
                                        SmallOrchardEpisode(kPickSeed + 1)};
  configs[0].time_limit = 8;
  configs[1].time_limit = 5;  // the shorter one ends first; the other steps on alone
  const std::vector<EpisodeResult> together = RunEpisodesInterleaved(configs);
  ASSERT_EQ(together.size(), 2u);
  for (size_t i = 0; i < configs.size(); ++i) {
    const EpisodeResult alone = RunEpisode(configs[i]);
    EXPECT_EQ(together[i].physics_steps, alone.physics_steps) << i;
    EXPECT_EQ(together[i].frames, alone.frames) << i;
    EXPECT_EQ(together[i].final_position, alone.final_position) << i << ": bit-identical physics";
    EXPECT_EQ(together[i].attempts.size(), alone.attempts.size()) << i;
  }
  EXPECT_NE(together[0].physics_steps, together[1].physics_steps);
}

// The detector on its own thread gives the serial loop's episode bit for bit: its
// boxes are waited for when the latency model delivers them, not when they happen to be ready.
TEST(EpisodeTest, PipelinedDetectionGivesTheSerialEpisode) {
  for (const char* detector : {"color", "oracle"}) {
    EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
    c.detector.name = detector;
    c.time_limit = 8;
    c.pipelined_detection = true;
    const EpisodeResult pipelined = RunEpisode(c);
    c.pipelined_detection = false;
    const EpisodeResult serial = RunEpisode(c);
    EXPECT_EQ(pipelined.physics_steps, serial.physics_steps) << detector;
    EXPECT_EQ(pipelined.final_position, serial.final_position) << detector;
    EXPECT_EQ(pipelined.attempts.size(), serial.attempts.size()) << detector;
    EXPECT_EQ(pipelined.frames_dropped, serial.frames_dropped) << detector;
    ASSERT_EQ(pipelined.evaluated_frames.size(), serial.evaluated_frames.size()) << detector;
    ASSERT_GT(serial.evaluated_frames.size(), 50u);
    size_t boxes = 0;
    for (size_t i = 0; i < serial.evaluated_frames.size(); ++i) {
      const FrameRecord &p = pipelined.evaluated_frames[i], &s = serial.evaluated_frames[i];
      EXPECT_EQ(p.frame, s.frame);
      ASSERT_EQ(p.detections.size(), s.detections.size()) << detector << " frame " << s.frame;
      for (size_t k = 0; k < s.detections.size(); ++k) {
        EXPECT_EQ(p.detections[k].bbox, s.detections[k].bbox);
        EXPECT_EQ(p.detections[k].score, s.detections[k].score);
      }
      boxes += s.detections.size();
    }
    EXPECT_GT(boxes, 0u) << detector << ": the comparison saw boxes";
    EXPECT_GT(pipelined.stages.detect_wait, 0.0) << "the loop waited for the detection thread";
  }
}

// The onboard frames (RGB and depth) the detector got, from the frame callback.
struct SeenFrames {
  std::vector<std::vector<std::uint8_t>> rgb;
  std::vector<std::vector<float>> depth;
  std::vector<Eigen::Vector3d> camera;  // m, world, the camera's position
};
SeenFrames RunAndWatch(const EpisodeConfig& c) {
  SeenFrames seen;
  EpisodeCallbacks callbacks;
  callbacks.frame = [&](const sim::Frame& f) {
    seen.rgb.push_back(f.rgb);
    seen.depth.push_back(f.depth);
    seen.camera.push_back(f.T_world_camera.translation());
  };
  RunEpisode(c, &callbacks);
  return seen;
}

TEST(EpisodeTest, SensorEffectsChangeTheDetectorInputDeterministically) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.time_limit = 0.1;  // 3 frames
  const SeenFrames clean = RunAndWatch(c);
  c.sensor.gaussian_noise = 8;
  c.sensor.jpeg_quality = 40;
  const SeenFrames noisy = RunAndWatch(c), again = RunAndWatch(c);
  ASSERT_EQ(clean.rgb.size(), 3u);
  ASSERT_EQ(noisy.rgb.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NE(noisy.rgb[i], clean.rgb[i]) << "frame " << i;
    EXPECT_EQ(noisy.rgb[i], again.rgb[i]) << "frame " << i << ": same seed, same bytes";
    EXPECT_EQ(noisy.depth[i], clean.depth[i]) << "frame " << i << ": depth is not perturbed";
  }
  EXPECT_NE(noisy.rgb[0], noisy.rgb[1]) << "each frame draws its own noise";
  double sum = 0;  // Gaussian noise of 8 DN plus JPEG at 40: a few DN per byte on average
  for (size_t k = 0; k < clean.rgb[0].size(); ++k)
    sum += std::abs(int{noisy.rgb[0][k]} - int{clean.rgb[0][k]});
  EXPECT_GT(sum / clean.rgb[0].size(), 2.0);
}

TEST(EpisodeTest, RealisticSensingMeasuresDepthAndDelaysDetections) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.time_limit = 1.0;  // 30 frames
  SetIdealSensing(&c);
  const SeenFrames ideal = RunAndWatch(c);
  const EpisodeResult ideal_result = RunEpisode(c);
  EXPECT_EQ(ideal_result.detection_delay_ms, 0.0);
  EXPECT_EQ(ideal_result.frames_dropped, 0);

  c.depth = StereoDepthParams{};
  c.detection_latency = DetectionLatencyParams{};
  c.imu = ImuErrorParams{};
  c.calibration = CalibrationErrorParams{};
  c.rotors = RotorModelParams{};
  const SeenFrames real = RunAndWatch(c);
  ASSERT_EQ(real.depth.size(), ideal.depth.size());
  // The measured depth errs around the rendered one by about z^2 sigma_d / (f B), and has holes.
  double sum2 = 0, sigma2 = 0;
  int both = 0, holes = 0, hits = 0;
  for (size_t k = 0; k < ideal.depth[0].size(); ++k) {
    const float z = ideal.depth[0][k], m = real.depth[0][k];
    if (z <= 0) continue;
    ++hits;
    if (m == 0) {
      ++holes;
      continue;
    }
    if (std::abs(m - z) > 0.2f) continue;  // an edge pixel: depth of the other side
    sum2 += (m - z) * (m - z);
    sigma2 += std::pow(StereoDepthSigma(c.depth, z), 2);
    ++both;
  }
  ASSERT_GT(both, 1000);
  EXPECT_NEAR(std::sqrt(sum2 / both), std::sqrt(sigma2 / both), 0.3 * std::sqrt(sigma2 / both));
  EXPECT_GT(holes, 0);
  EXPECT_LT(holes, hits / 2);

  const EpisodeResult r = RunEpisode(c);
  EXPECT_EQ(r.frames_dropped, 0) << "a 10 ms detector keeps up with 30 Hz";
  EXPECT_NEAR(r.detection_delay_ms, 14.0, 1.5);
  c.detection_latency.inference = 0.050;  // slower than the camera: every other frame dropped
  const EpisodeResult slow = RunEpisode(c);
  EXPECT_NEAR(slow.frames_dropped, slow.frames / 2.0, 2.0);
}

// The odometry's errors scale with each frame's trackable share (docs/sensing.md, "Odometry near
// foliage"): with every pixel nearer than feature_near each frame is at the cap, and with the
// share at or above the nominal one the episode is the one without the model.
TEST(EpisodeTest, OdometryDegradesWithTheTrackableShareOfEachFrame) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.time_limit = 0.5;  // 15 frames
  const EpisodeResult nominal = RunEpisode(c);
  c.odometry.foliage_degradation = false;
  const EpisodeResult off = RunEpisode(c);
  EXPECT_EQ(off.odometry_degraded_frames, 0);
  EXPECT_EQ(off.odometry_degradation_max, 1.0);
  if (nominal.odometry_degraded_frames == 0) {
    EXPECT_EQ(off.final_position, nominal.final_position);
  }

  c.odometry.foliage_degradation = true;
  c.odometry.feature_near = 900;  // nothing in view is trackable
  c.odometry.feature_far = 1000;
  const EpisodeResult blind = RunEpisode(c);
  EXPECT_EQ(blind.odometry_degraded_frames, blind.frames);
  EXPECT_EQ(blind.odometry_degradation_max, c.odometry.max_degradation);
  EXPECT_EQ(blind.odometry_degradation_mean, c.odometry.max_degradation);
  EXPECT_NE(blind.final_position, off.final_position) << "the controller flies on the estimate";
}

TEST(EpisodeTest, VehicleStartOffsetMovesTheFirstFrame) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.time_limit = 0.01;
  const SeenFrames at_spawn = RunAndWatch(c);
  c.start_offset = {0.2, -0.1, 0.3};
  const SeenFrames offset = RunAndWatch(c);
  ASSERT_FALSE(at_spawn.camera.empty());
  ASSERT_FALSE(offset.camera.empty());
  EXPECT_LT((offset.camera[0] - at_spawn.camera[0] - c.start_offset).norm(), 1e-6);  // float poses
}

TEST(EpisodeTest, WindPushesTheHoverDownwindAndIsSeeded) {
  EpisodeConfig c = SmallOrchardEpisode(kPickSeed);
  c.time_limit = 2;
  const SeenFrames calm = RunAndWatch(c);
  c.wind.mean_speed = 8;  // 1/2 rho CdA w^2 = 2.4 N towards +y
  c.wind.direction_deg = 90;
  c.wind.turbulence = 1;
  const SeenFrames windy = RunAndWatch(c), again = RunAndWatch(c);
  ASSERT_EQ(windy.camera.size(), calm.camera.size());
  // Before the position loop pushes back, the vehicle is blown downwind: the largest deviation
  // from the calm flight in the first half second is along +y.
  Eigen::Vector3d largest = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < windy.camera.size(); ++i) {
    const Eigen::Vector3d d = windy.camera[i] - calm.camera[i];
    if (i % 10 == 0) std::cout << "t " << i / 30.0 << " s: drift " << d.transpose() << " m\n";
    if (i <= 15 && d.norm() > largest.norm()) largest = d;
  }
  EXPECT_GT(largest.y(), 0.005) << "pushed downwind";
  EXPECT_GT(largest.y(), 2 * std::abs(largest.x())) << "mostly along the wind";
  EXPECT_EQ(windy.camera, again.camera) << "same seed, same gusts";
}

}  // namespace
}  // namespace ffd::eval
