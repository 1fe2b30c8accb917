// `ffdtb sweep` on a detector-only sweep, rendering for real (assets/scenarios/sweeps/
// detector_noise_ci.yaml: oracle and colour baseline at read noise 0 and 50 DN, 2 scenes x 2
// views), and an ONNX export of the shipped FFD against `ffd` itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "ffdtb/source_dir.h"
#include "tests/eval/tool/run_tool.h"
#include "tests/eval/tool/sweep_test_util.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using testing::Result;
using testing::RunTool;

const std::string kAssets = FFDTB_SOURCE_DIR "/assets/scenarios";

using testing::Column;
using testing::ParseCsv;

std::string Read(const fs::path& path) { return testing::ReadFile(path); }

class CliDetectorSweepTest : public testing::TempDirTest {};

TEST_F(CliDetectorSweepTest, OracleStaysPerfectWhileTheColourBaselineDropsWithNoise) {
  const std::string cmd =
      "sweep " + kAssets + "/sweeps/detector_noise_ci.yaml -j 2 --out " + (dir_ / "out").string();
  const Result r = RunTool(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("detector-only  2 images per run (preset tree): oracle, color"),
            std::string::npos)
      << r.output;
  const auto rows = ParseCsv(Read(dir_ / "out" / "sweep.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 2) << Read(dir_ / "out" / "sweep.csv");  // (point, detector)
  const auto& h = rows[0];
  auto col = [&](const std::string& name) { return Column(h, name); };
  const size_t noise = col("sensor.gaussian_noise"), det = col("detector"), ap = col("AP"),
               ap50 = col("AP50"), images = col("images"), gt = col("gt"), exc = col("exceptions");
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> by;
  for (size_t i = 1; i < rows.size(); ++i) {
    by[{rows[i][noise], rows[i][det]}] = rows[i];
    EXPECT_EQ(rows[i][images], "4");
    EXPECT_EQ(rows[i][exc], "0");
    EXPECT_GT(std::stoi(rows[i][gt]), 8);  // a tree of 40 fruit: several per view
  }
  auto cell = [&](const std::string& n, const std::string& d, size_t c) {
    return by[std::make_pair(n, d)].at(c);
  };
  for (const char* n : {"0", "50"}) {
    EXPECT_EQ(std::stod(cell(n, "oracle", ap)), 1.0) << n;
    EXPECT_EQ(std::stod(cell(n, "oracle", ap50)), 1.0) << n;
    // Both detectors saw the same images: the same ground truth.
    EXPECT_EQ(cell(n, "oracle", gt), cell(n, "color", gt));
  }
  const double clean = std::stod(cell("0", "color", ap)),
               noisy = std::stod(cell("50", "color", ap));
  EXPECT_GT(clean, 0.2) << "colour baseline on clean images";
  EXPECT_LT(noisy, clean - 0.1) << "colour baseline at 50 DN read noise";
  for (const char* metric : {"AP", "AP_S", "AP50"}) {
    const std::string png =
        Read(dir_ / "out" / "plots" / (std::string(metric) + "__sensor.gaussian_noise.png"));
    ASSERT_GT(png.size(), 1000u) << metric;
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
  // Rerunning resumes: nothing is rendered again and the CSV's metrics are unchanged.
  const std::string before = Read(dir_ / "out" / "sweep.csv");
  const Result again = RunTool(cmd);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("4 runs: 4 resumed, 0 run now"), std::string::npos) << again.output;
  EXPECT_EQ(Read(dir_ / "out" / "sweep.csv"), before);
}

TEST_F(CliDetectorSweepTest, ABadDetectorIsOneLineNamingTheKeyAndNothingIsWritten) {
  const fs::path sweep = dir_ / "bad.yaml";
  std::ofstream(sweep) << "version: 1\nbase: " << kAssets << "/tree_eval.yaml\n"
                       << "detectors: [{name: oracle}, {name: yolo}]\n"
                       << "axes: {sensor.gaussian_noise: [0, 5]}\n";
  const Result r = RunTool("sweep " + sweep.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("detectors[1].name"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("yolo"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// Any ONNX model is a sweep's detector: the shipped FFD exported to ONNX, read back by the `onnx`
// detector, scores exactly what `ffd` scores on the same rendered images.
TEST_F(CliDetectorSweepTest, AnOnnxExportScoresWhatFfdScores) {
  const std::string onnx = (dir_ / "ffd.onnx").string();
  const Result exported =
      RunTool("export-onnx " FFDTB_SOURCE_DIR "/assets/models/ffd_default.safetensors " + onnx);
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const fs::path sweep = dir_ / "onnx.yaml";
  std::ofstream(sweep) << "version: 1\nbase: " << kAssets << "/tree_eval.yaml\n"
                       << "detectors: [{name: onnx, weights: " << onnx << "}, {name: ffd}]\n"
                       << "eval_set: {preset: tree, views_per_scene: 2}\n"
                       << "axes: {sensor.gaussian_noise: [0]}\nseeds: {first: 0, count: 1}\n";
  const Result r = RunTool("sweep " + sweep.string() + " --out " + (dir_ / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = ParseCsv(Read(dir_ / "out" / "sweep.csv"));
  ASSERT_EQ(rows.size(), 3u) << Read(dir_ / "out" / "sweep.csv");
  const size_t det = Column(rows[0], "detector"), ap = Column(rows[0], "AP"),
               n = Column(rows[0], "detections");
  EXPECT_EQ(rows[1][det], "onnx");
  EXPECT_EQ(rows[2][det], "ffd");
  EXPECT_GT(std::stod(rows[1][ap]), 0.3) << "the shipped model on clean images";
  EXPECT_EQ(rows[1][ap], rows[2][ap]);
  EXPECT_EQ(rows[1][n], rows[2][n]);
}

}  // namespace
}  // namespace ffd::eval
