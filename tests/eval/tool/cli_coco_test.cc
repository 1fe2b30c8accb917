// Any COCO folder in: JPEG photos of another size than the detector's input, through
// `ffdtb coco-fit`, `ffdtb detect` and `ffdtb eval-detections` as a user runs them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "common/file_io.h"
#include "eval/metrics/coco_io.h"
#include "tests/eval/tool/run_tool.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using testing::Result;
using testing::RunTool;

// A 320x320 "photo": red discs on foliage green, JPEG, with its COCO file. Disc k at (cx, cy, r).
struct Disc {
  double cx, cy, r;
};
const Disc kDiscs[] = {{60, 40, 14}, {200, 160, 18}, {280, 300, 12}, {150, 20, 15}};

class CliCocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ffdtb_cli_coco_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "photos/images");
    cv::Mat img(320, 320, CV_8UC3, cv::Scalar(45, 130, 40));  // BGR
    nlohmann::json anns = nlohmann::json::array();
    int id = 1;
    for (const Disc& d : kDiscs) {
      cv::circle(img, cv::Point(static_cast<int>(d.cx), static_cast<int>(d.cy)),
                 static_cast<int>(d.r), cv::Scalar(35, 30, 200), cv::FILLED);
      anns.push_back({{"id", id++},
                      {"image_id", 7},
                      {"category_id", 1},
                      {"bbox", {d.cx - d.r, d.cy - d.r, 2 * d.r + 1, 2 * d.r + 1}}});
    }
    ASSERT_TRUE(cv::imwrite((dir_ / "photos/images/a.jpg").string(), img));
    const nlohmann::json coco = {
        {"images", {{{"id", 7}, {"file_name", "images/a.jpg"}, {"width", 320}, {"height", 320}}}},
        {"annotations", anns},
        {"categories", {{{"id", 1}, {"name", "fruit"}}}}};
    WriteFileAtomic((dir_ / "photos/annotations.json").string(), coco.dump());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& rel) const { return (dir_ / rel).string(); }
  fs::path dir_;
};

TEST_F(CliCocoTest, TilesCoverThePhotoAtItsOwnScaleAndCropsMarkCutBoxesIgnore) {
  Result r = RunTool("coco-fit " + P("photos") + " --out " + P("tiles") + " --fit tiles");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CocoGroundTruth tiles = ReadCocoGroundTruth(P("tiles/annotations.json"));
  ASSERT_EQ(tiles.image_ids.size(), 2u);  // top 0..256 and bottom 64..320
  EXPECT_TRUE(fs::is_regular_file(P("tiles/data.safetensors")));
  // The disc at y 300 lies in the bottom window only, shifted up by 64 px.
  bool found = false;
  for (const GroundTruthBox& b : tiles.annotations) {
    if (b.image_id == 2 && std::abs(b.bbox.x0 - 268) < 1e-6) {
      found = true;
      EXPECT_NEAR(b.bbox.y0, 288 - 64, 1e-6);
      EXPECT_FALSE(b.ignore);
    }
  }
  EXPECT_TRUE(found) << r.output;

  r = RunTool("coco-fit " + P("photos") + " --out " + P("crop") + " --fit crop --format coco");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CocoGroundTruth crop = ReadCocoGroundTruth(P("crop/annotations.json"));
  ASSERT_EQ(crop.image_ids.size(), 1u);
  EXPECT_TRUE(fs::is_regular_file(P("crop/" + crop.file_names[0])));
  int ignored = 0;
  for (const GroundTruthBox& b : crop.annotations) ignored += b.ignore;
  // The centre window is y 32..288: the disc at y 20 (5..36) keeps 4 of 31 rows, below half.
  EXPECT_EQ(ignored, 1);
  // Never writes over the input or the working directory, even with --overwrite.
  r = RunTool("coco-fit " + P("photos") + " --out " + P("photos") + " --overwrite");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(fs::is_regular_file(P("photos/images/a.jpg")));
  r = RunTool("coco-fit " + P("photos") + " --out . --overwrite");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("working directory"), std::string::npos) << r.output;
  // Refuses to overwrite without --overwrite, naming the folder.
  r = RunTool("coco-fit " + P("photos") + " --out " + P("crop") + " --fit crop");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
}

TEST_F(CliCocoTest, DetectReadsJpegsOfAnySizeAndBoxesComeBackInPhotoPixels) {
  Result r = RunTool("detect " + P("photos") + " --detector color --out " + P("dt.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunTool("eval-detections --gt " + P("photos/annotations.json") + " --dt " + P("dt.json") +
              " --out " + P("eval.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The colour detector finds every disc at the photo's own pixels: AP50 1.
  const nlohmann::json eval = nlohmann::json::parse(ReadFile(P("eval.json")));
  EXPECT_DOUBLE_EQ(eval["summary"]["AP50"].get<double>(), 1.0) << r.output;
}

// --previews draws what a user would look at: the photo at twice its size with the detections
// in red, one PNG an image (the folder has one image, so one of the three asked for).
TEST_F(CliCocoTest, DetectPreviewsDrawTheDetectionsOnThePhoto) {
  const Result r = RunTool("detect " + P("photos") + " --detector color --out " + P("dt.json") +
                           " --previews 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("wrote    1 previews"), std::string::npos) << r.output;
  const cv::Mat preview = cv::imread(P("dt_previews/7.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(preview.empty()) << r.output;
  EXPECT_EQ(preview.cols, 640);
  EXPECT_EQ(preview.rows, 640);
  cv::Mat red;
  cv::inRange(preview, cv::Scalar(0, 0, 255), cv::Scalar(0, 0, 255), red);
  // Four boxes of at least 50 px a side at twice the size (the smallest disc is 25 px across),
  // outlined 2 px wide: 1600 red pixels or more; half of that leaves room for clipped corners.
  EXPECT_GT(cv::countNonZero(red), 800) << "every disc boxed";
}

TEST_F(CliCocoTest, AMissingPhotoIsOneLineNamingIt) {
  fs::remove(P("photos/images/a.jpg"));
  const Result r = RunTool("detect " + P("photos") + " --detector color --out " + P("dt.json"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("images/a.jpg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(P("dt.json")));
}

}  // namespace
}  // namespace ffd::eval
