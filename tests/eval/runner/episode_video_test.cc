// FrameSampler: evenly spaced sample frames from an episode of unknown length; H264Writer: MP4s
// browsers play.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/runner/episode_video.h"
#include "eval/runner/h264_writer.h"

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
  const std::vector<ffd::Detection> boxes = {{{10, 10, 30, 30}, 0.9f}};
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

// ffprobe's answer for the first video stream's `entry` (codec_name, nb_read_frames, ...).
std::string Probe(const fs::path& file, const std::string& entry) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=" +
      entry + " -of default=nw=1:nk=1 '" + file.string() + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return "";
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof(buf), pipe)) out += buf;
  ::pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

TEST(H264WriterTest, WritesH264ThatFfprobeReadsFrameForFrame) {
  const fs::path dir = fs::temp_directory_path() / ("ffdtb_h264_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "clip.mp4";
  H264Writer writer(file.string(), 64, 48, 30);
  for (int i = 0; i < 30; ++i) writer.Write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 8, 90, 200)));
  EXPECT_FALSE(fs::exists(file)) << "only under its name once complete";
  writer.Close();
  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file.string() + ".part"));
  EXPECT_EQ(Probe(file, "codec_name"), "h264");
  EXPECT_EQ(Probe(file, "pix_fmt"), "yuv420p") << "the chroma format browsers decode";
  EXPECT_EQ(Probe(file, "nb_read_frames"), "30");
  fs::remove_all(dir);
}

TEST(H264WriterTest, AnAbandonedVideoLeavesNoFile) {
  const fs::path dir = fs::temp_directory_path() / ("ffdtb_h264_ab_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "clip.mp4";
  {
    H264Writer writer(file.string(), 64, 48, 30);
    writer.Write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  }  // an episode that threw: no Close()
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file.string() + ".part"));
  fs::remove_all(dir);
}

TEST(H264WriterTest, RefusesOddSizesAndAMissingEncoder) {
  EXPECT_THROW(H264Writer("/tmp/x.mp4", 63, 48, 30), std::invalid_argument);
  H264Options options;
  options.ffmpeg = "ffmpeg-that-does-not-exist";
  try {
    H264Writer writer("/tmp/x.mp4", 64, 48, 30, options);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start 'ffmpeg-that-does-not-exist'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ffd::eval
