#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenes/coco.h"

namespace ffd::scenes {
namespace {

TEST(RleTest, EncodesColumnMajorStartingWithZeros) {
  // 3x2 image (w = 3, h = 2); set pixels (u, v) = (0, 0), (0, 1), (2, 1).
  const int w = 3, h = 2;
  const std::vector<int> pixels = {0 * w + 0, 1 * w + 0, 1 * w + 2};
  // Column-major order: (0,0) (0,1) (1,0) (1,1) (2,0) (2,1) -> 1 1 0 0 0 1.
  EXPECT_EQ(EncodeRle(pixels, w, h), (std::vector<int>{0, 2, 3, 1}));
  EXPECT_EQ(DecodeRle(EncodeRle(pixels, w, h), w, h), (std::vector<int>{0, 3, 5}));
  EXPECT_EQ(EncodeRle({}, w, h), (std::vector<int>{6}));
}

GroundTruth TwoFruit() {
  GroundTruth gt;
  gt.width = 8;
  gt.height = 6;
  FruitLabel a;  // a 2x2 square at u 1..2, v 1..2
  a.fruit = 0;
  a.pixels = {1 * 8 + 1, 1 * 8 + 2, 2 * 8 + 1, 2 * 8 + 2};
  a.visible_pixels = 4;
  a.unoccluded_pixels = 5;
  a.visible_fraction = 0.8;
  a.box = {1, 1, 3, 3};
  FruitLabel b;  // one pixel at (7, 5), on the ground, ignored
  b.fruit = 1;
  b.pixels = {5 * 8 + 7};
  b.visible_pixels = 1;
  b.unoccluded_pixels = 1;
  b.visible_fraction = 1;
  b.box = {7, 5, 8, 6};
  b.on_ground = true;
  b.ignore = true;
  FruitLabel hidden;  // fully occluded: counted, not annotated
  hidden.fruit = 2;
  hidden.unoccluded_pixels = 9;
  hidden.ignore = true;
  gt.fruit = {a, b, hidden};
  return gt;
}

// Sizes and counts from a file: an image of height 0 divided by zero, counts past the image
// allocated without end.
TEST(RleTest, DecodeRefusesSizesAndCountsThatDoNotFit) {
  EXPECT_THROW(DecodeRle({0, 3}, 4, 0), std::invalid_argument);
  EXPECT_THROW(DecodeRle({0, 3}, 0, 4), std::invalid_argument);
  EXPECT_THROW(DecodeRle({0, -3}, 2, 2), std::invalid_argument);
  EXPECT_THROW(DecodeRle({1, 2000000000}, 2, 2), std::invalid_argument);
  EXPECT_EQ(DecodeRle({1, 3}, 2, 2).size(), 3u);
}

TEST(CocoTest, StatsAndCheckReportMalformedFilesInsteadOfCrashing) {
  nlohmann::json coco = {{"images", {{{"id", 1}, {"width", 4}, {"height", 0}}}},
                         {"annotations",
                          {{{"id", 1},
                            {"image_id", 1},
                            {"bbox", {0, 0, 2, 2}},
                            {"area", 4},
                            {"visible_fraction", 1.0},
                            {"segmentation", {{"size", {0, 4}}, {"counts", {0, 4}}}}}}}};
  const std::vector<std::string> problems = CheckCoco(coco);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.back().find("sizes must be positive"), std::string::npos) << problems.back();
  coco["annotations"][0]["bbox"] = {0, 0};
  EXPECT_THROW(ComputeStats(coco), std::runtime_error);
  EXPECT_FALSE(CheckCoco(coco).empty());
}

TEST(CocoTest, WrittenFileLoadsBackConsistent) {
  CocoBuilder builder;
  CocoImageInfo image;
  image.file_name = "images/000001.png";
  EXPECT_EQ(builder.AddImage(image, TwoFruit()), 1);
  image.file_name = "images/000002.png";
  EXPECT_EQ(builder.AddImage(image, TwoFruit()), 2);
  const std::string path =
      (std::filesystem::temp_directory_path() / "ffdtb_coco_test.json").string();
  builder.Write(path);
  const nlohmann::json coco = LoadCocoJson(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(CheckCoco(coco).empty()) << CheckCoco(coco).front();
  ASSERT_EQ(coco["images"].size(), 2u);
  ASSERT_EQ(coco["annotations"].size(), 4u);
  const auto& a = coco["annotations"][0];
  EXPECT_EQ(a["id"], 1);
  EXPECT_EQ(a["image_id"], 1);
  EXPECT_EQ(a["bbox"], nlohmann::json({1.0, 1.0, 2.0, 2.0}));
  EXPECT_EQ(a["area"], 4);
  EXPECT_EQ(a["iscrowd"], 0);
  EXPECT_EQ(a["mask_value"], 1);
  const auto& b = coco["annotations"][1];
  EXPECT_EQ(b["bbox"], nlohmann::json({7.0, 5.0, 1.0, 1.0}));
  EXPECT_EQ(b["on_ground"], 1);
  EXPECT_EQ(b["ignore"], 1);
  EXPECT_EQ(coco["annotations"][3]["id"], 4);
  EXPECT_EQ(coco["annotations"][3]["image_id"], 2);
  EXPECT_EQ(coco["images"][0]["fully_occluded"], 1);

  const DatasetStats stats = ComputeStats(coco);
  EXPECT_EQ(stats.images, 2);
  EXPECT_EQ(stats.instances, 2);
  EXPECT_EQ(stats.ignored, 2);
  EXPECT_DOUBLE_EQ(stats.instances_per_image, 1.0);
  EXPECT_DOUBLE_EQ(stats.mean_size, 2.0);
}

TEST(CocoTest, CheckFindsInconsistentAnnotations) {
  CocoBuilder builder;
  builder.AddImage({}, TwoFruit());
  nlohmann::json coco = builder.json();
  coco["annotations"][0]["area"] = 5;
  coco["annotations"][1]["bbox"][0] = 6.0;
  const auto problems = CheckCoco(coco);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("area 5 != mask pixels 4"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("bbox"), std::string::npos) << problems[1];
}

}  // namespace
}  // namespace ffd::scenes
