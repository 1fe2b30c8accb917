// FrameSampler: evenly spaced sample frames from an episode of unknown length.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "eval/runner/episode_video.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

sim::Frame GreyFrame() {
  sim::Frame f;
  f.intrinsics = sim::Intrinsics::FromFovy(60, 64, 48);
  f.rgb.assign(64 * 48 * 3, 128);
  return f;
}

std::vector<std::string> Names(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) out.push_back(fs::path(p).filename().string());
  return out;
}

TEST(FrameSamplerTest, KeepsCountFramesEvenlySpacedFromTheFirst) {
  const fs::path dir = fs::temp_directory_path() / ("ffdtb_sampler_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const sim::Frame frame = GreyFrame();
  const std::vector<detector::Detection> boxes = {{{10, 10, 30, 30}, 0.9f}};
  FrameSampler sampler(4);
  for (int i = 0; i < 100; ++i) sampler.Offer(i, i / 30.0, frame, boxes, nullptr);
  // Kept at the end: every 16th frame (0, 16, ..., 96), of which four evenly.
  const std::vector<std::string> paths = sampler.Write(dir.string());
  EXPECT_EQ(Names(paths), (std::vector<std::string>{"sample_000000.png", "sample_000032.png",
                                                    "sample_000064.png", "sample_000096.png"}));
  for (const std::string& p : paths) EXPECT_GT(fs::file_size(p), 100u) << p;
  fs::remove_all(dir);
}

TEST(FrameSamplerTest, ShortEpisodesWriteEveryFrame) {
  const fs::path dir =
      fs::temp_directory_path() / ("ffdtb_sampler_short_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  FrameSampler sampler(5);
  for (int i = 0; i < 2; ++i) sampler.Offer(i, 0, GreyFrame(), {}, nullptr);
  EXPECT_EQ(Names(sampler.Write(dir.string())),
            (std::vector<std::string>{"sample_000000.png", "sample_000001.png"}));
  fs::remove_all(dir);
}

TEST(FrameSamplerTest, RefusesACountBelowOne) {
  EXPECT_THROW(FrameSampler(0), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::eval
