// COCO files in and results out: the file path agrees with the streaming path bit for bit, and
// bad input fails with the file, the entry and the value in one message, before anything is
// written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/file_io.h"
#include "eval/metrics/coco_io.h"
#include "eval/metrics/duplicate_rate.h"
#include "eval/metrics/pr_curves.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A fresh folder per test (tests run as separate processes, possibly in parallel).
fs::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       ("ffdtb_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// Random dense-ish data as COCO JSON: images with shuffled, gappy ids, two categories, crowds,
// visibility on some objects, decimal coordinates, tied scores.
struct Dataset {
  json gt, dt;
};
Dataset MakeDataset(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Dataset data;
  data.gt = {{"images", json::array()},
             {"annotations", json::array()},
             {"categories", {{{"id", 1}, {"name", "apple"}}, {{"id", 2}, {"name", "pear"}}}}};
  data.dt = json::array();
  std::vector<int> ids = {40, 3, 17, 8, 25, 11, 2, 31};
  int annotation_id = 1;
  for (int image_id : ids) {
    data.gt["images"].push_back({{"id", image_id}, {"width", 640}, {"height", 480}});
    for (int g = 0; g < 10; ++g) {
      const double x = std::round(600 * u(rng) * 10) / 10, y = std::round(440 * u(rng) * 10) / 10;
      const double w = 3 + std::round(50 * u(rng) * 10) / 10,
                   h = 3 + std::round(50 * u(rng) * 10) / 10;
      json a = {{"id", annotation_id++}, {"image_id", image_id}, {"category_id", 1 + g % 2},
                {"bbox", {x, y, w, h}},  {"area", w * h * 0.8},  {"iscrowd", g == 9 ? 1 : 0}};
      if (g % 3 == 0) a["visible_fraction"] = u(rng);
      data.gt["annotations"].push_back(a);
      if (u(rng) < 0.8) {
        data.dt.push_back(
            {{"image_id", image_id},
             {"category_id", 1 + g % 2},
             {"bbox", {x + 4 * u(rng) - 2, y + 4 * u(rng) - 2, w * (0.8 + 0.4 * u(rng)), h}},
             {"score", std::round(u(rng) * 20) / 20}});  // many ties
      }
    }
    for (int d = 0; d < 5; ++d) {
      data.dt.push_back({{"image_id", image_id},
                         {"category_id", 1 + d % 2},
                         {"bbox", {600 * u(rng), 440 * u(rng), 20.5, 20.25}},
                         {"score", std::round(u(rng) * 20) / 20}});
    }
  }
  return data;
}

TEST(CocoIo, StreamingAndFilePathsGiveIdenticalResults) {
  const Dataset data = MakeDataset(7);
  const CocoGroundTruth gt = ParseCocoGroundTruth(data.gt.dump(), "gt.json");
  const std::vector<Detection> detections = ParseCocoDetections(data.dt.dump(), "dt.json", gt);
  const EvalResult from_files = EvaluateCoco(gt, detections, EvalParams{});

  // Streaming: the same boxes built in code, frames in reverse id order.
  EvalParams params;
  params.category_ids = {1, 2};
  Evaluator streaming(params);
  std::vector<int64_t> ids = gt.image_ids;
  std::reverse(ids.begin(), ids.end());
  for (int64_t image_id : ids) {
    std::vector<GroundTruthBox> frame_gt;
    std::vector<Detection> frame_dt;
    for (const json& a : data.gt["annotations"]) {
      if (a["image_id"] != image_id) continue;
      GroundTruthBox g;
      g.id = a["id"];
      g.image_id = image_id;
      g.category_id = a["category_id"];
      g.bbox = Box::FromXywh(a["bbox"][0], a["bbox"][1], a["bbox"][2], a["bbox"][3]);
      g.area = a["area"].get<double>();
      g.iscrowd = a["iscrowd"] == 1;
      if (a.contains("visible_fraction")) g.visible_fraction = a["visible_fraction"].get<double>();
      frame_gt.push_back(g);
    }
    for (const json& d : data.dt) {
      if (d["image_id"] != image_id) continue;
      frame_dt.push_back({image_id, d["category_id"],
                          Box::FromXywh(d["bbox"][0], d["bbox"][1], d["bbox"][2], d["bbox"][3]),
                          d["score"]});
    }
    streaming.AddFrame(image_id, frame_gt, frame_dt);
  }
  const EvalResult streamed = streaming.Evaluate();
  EXPECT_EQ(from_files.category_ids, streamed.category_ids);
  EXPECT_EQ(from_files.precision, streamed.precision);  // bit for bit
  EXPECT_EQ(from_files.recall, streamed.recall);
  EXPECT_EQ(FormatSummary(from_files, Summarize(from_files)),
            FormatSummary(streamed, Summarize(streamed)));
  EXPECT_GT(Summarize(from_files)[0].value, 0.1);
}

TEST(CocoIo, MalformedJsonNamesPathAndBytePosition) {
  const fs::path path = TempDir() / "gt.json";
  // The second comma of "[1, 2,,]" is byte 18 (1-based) of the text: nlohmann reports it there.
  WriteText(path, R"({"images": [1, 2,,]})");
  try {
    ReadCocoGroundTruth(path.string());
    ADD_FAILURE() << "malformed JSON was accepted";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": malformed JSON at byte 18: ", 0), 0u) << message;
    EXPECT_NE(message.find("line 1, column 18"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
  }
  fs::remove_all(path.parent_path());
}

TEST(CocoIo, DetectionForUnknownImageIsAnError) {
  const CocoGroundTruth gt = ParseCocoGroundTruth(MakeDataset(1).gt.dump(), "gt.json");
  const std::string dt = R"([{"image_id": 3, "category_id": 1, "bbox": [0, 0, 5, 5], "score": 0.5},
                            {"image_id": 99, "category_id": 1, "bbox": [0, 0, 5, 5], "score": 0.5}])";
  try {
    ParseCocoDetections(dt, "dt.json", gt);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dt.json: [1]: image_id 99 is not in the ground truth gt.json");
  }
}

TEST(CocoIo, NegativeOrMissingBoxesAndScoresAreErrors) {
  const CocoGroundTruth gt = ParseCocoGroundTruth(MakeDataset(1).gt.dump(), "gt.json");
  auto message = [&](const std::string& entry) {
    try {
      ParseCocoDetections("[" + entry + "]", "dt.json", gt);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"image_id": 3, "category_id": 1, "bbox": [0, 0, -5, 5], "score": 0.5})"),
            "dt.json: [0]: \"bbox\" width and height must be >= 0, got [0,0,-5,5]");
  EXPECT_EQ(message(R"({"image_id": 3, "category_id": 1, "bbox": [0, 0, 5, 5], "score": -0.25})"),
            "dt.json: [0]: score must be finite and >= 0, got -0.25");
  EXPECT_EQ(message(R"({"image_id": 3, "category_id": 1, "bbox": [0, 0, 5], "score": 0.5})"),
            "dt.json: [0]: \"bbox\" must be [x, y, w, h] (4 numbers), got [0,0,5]");
  EXPECT_EQ(message(R"({"image_id": 3, "category_id": 1, "bbox": [0, 0, 5, 5]})"),
            "dt.json: [0]: missing \"score\"");
  EXPECT_EQ(message(R"({"image_id": 3, "category_id": 1, "bbox": [0, "a", 5, 5], "score": 1})"),
            "dt.json: [0]: \"bbox\" must be [x, y, w, h] (4 numbers), got [0,\"a\",5,5]");
  EXPECT_EQ(message(R"(7)"), "dt.json: [0]: must be an object, got 7");
  EXPECT_EQ(message(R"({"image_id": 3, "category_id": 1, "bbox": [0, 0, 5, 5], "score": 1}, [1])"),
            "dt.json: [1]: must be an object, got [1]");
  try {
    ParseCocoDetections(R"({"image_id": 3})", "dt.json", gt);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(
        e.what(),
        "dt.json: detections must be a JSON array of {image_id, category_id, bbox, score}");
  }
  // JSON has no NaN literal: a NaN written by a careless exporter is malformed JSON.
  try {
    ParseCocoDetections(
        R"([{"image_id": 3, "category_id": 1, "bbox": [0, 0, 5, 5], "score": NaN}])", "dt.json",
        gt);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dt.json: malformed JSON at byte"), std::string::npos)
        << e.what();
  }
}

TEST(CocoIo, GroundTruthDefaultsAndUnknownCategories) {
  const std::string text = R"({"images": [{"id": 5}], "categories": [{"id": 1, "name": "apple"}],
    "annotations": [{"id": 1, "image_id": 5, "category_id": 1, "bbox": [10, 20, 30, 40]}]})";
  const CocoGroundTruth gt = ParseCocoGroundTruth(text, "gt.json");
  ASSERT_EQ(gt.annotations.size(), 1u);
  EXPECT_EQ(gt.annotations[0].bbox.x1, 40);
  EXPECT_EQ(gt.annotations[0].bbox.y1, 60);
  EXPECT_FALSE(gt.annotations[0].area.has_value());  // the box area (1200) is used
  EXPECT_EQ(gt.annotations[0].BucketArea(), 1200);
  EXPECT_FALSE(gt.annotations[0].iscrowd);
  int64_t unknown = 0;
  const auto dt = ParseCocoDetections(
      R"([{"image_id": 5, "category_id": 7, "bbox": [0, 0, 5, 5], "score": 1}])", "dt.json", gt,
      &unknown);
  EXPECT_TRUE(dt.empty());  // dropped, as COCOeval does, and counted
  EXPECT_EQ(unknown, 1);
  try {
    ParseCocoGroundTruth(R"({"images": [{"id": 5}], "categories": [{"id": 1}],
      "annotations": [{"id": 1, "image_id": 6, "category_id": 1, "bbox": [1, 2, 3, 4]}]})",
                         "gt.json");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "gt.json: annotations[0]: image_id 6 is not in \"images\"");
  }
  try {
    ParseCocoGroundTruth(R"({"images": [], "categories": [], "annotations": [3]})", "gt.json");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "gt.json: annotations[0]: must be an object, got 3");
  }
}

int RunTool(std::vector<std::string> args) {
  args.insert(args.begin(), "ffdtb");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return RunCli(static_cast<int>(argv.size()), argv.data());
}

TEST(EvalDetectionsCommand, PrintsCocoSummaryAndWritesJsonAndCurves) {
  const fs::path dir = TempDir();
  const Dataset data = MakeDataset(3);
  WriteText(dir / "gt.json", data.gt.dump());
  WriteText(dir / "dt.json", data.dt.dump());
  ::testing::internal::CaptureStdout();
  const int code = RunTool({"eval-detections", "--gt", (dir / "gt.json").string(), "--dt",
                            (dir / "dt.json").string(), "--sizes", "coco", "--out",
                            (dir / "results.json").string(), "--pr-curves", (dir / "pr").string()});
  const std::string out = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find(" Average Precision  (AP) @[ IoU=0.50:0.95 | area=   all | maxDets=100 ] = "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(" Average Recall     (AR) @[ IoU=0.50:0.95 | area= large | maxDets=100 ] = "),
            std::string::npos);
  const json results = json::parse(ReadFile((dir / "results.json").string()));
  ASSERT_EQ(results["stats"].size(), 12u);
  // The JSON holds what the library computes.
  const CocoGroundTruth gt = ParseCocoGroundTruth(data.gt.dump(), "gt");
  EvalParams params;
  params.area_buckets = AreaBuckets(SizePreset::kCoco);
  const EvalResult result = EvaluateCoco(gt, ParseCocoDetections(data.dt.dump(), "dt", gt), params);
  EXPECT_EQ(results["stats"][0].get<double>(), Summarize(result)[0].value);
  EXPECT_EQ(results["per_category"].size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "pr" / "pr_all.csv"));
  EXPECT_TRUE(fs::exists(dir / "pr" / "pr_category_2.csv"));
  EXPECT_EQ(fs::exists(dir / "pr" / "pr_all.png"), CanDrawPrCurves());
  const std::string csv = ReadFile((dir / "pr" / "pr_all.csv").string());
  EXPECT_EQ(csv.rfind("recall,iou0.50,iou0.55,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 102);  // header + 101 recall points
  fs::remove_all(dir);
}

TEST(EvalDetectionsCommand, BadInputWritesNothing) {
  const fs::path dir = TempDir();
  const Dataset data = MakeDataset(3);
  json dt = data.dt;
  dt.push_back({{"image_id", 12345}, {"category_id", 1}, {"bbox", {0, 0, 1, 1}}, {"score", 0.1}});
  WriteText(dir / "gt.json", data.gt.dump());
  WriteText(dir / "dt.json", dt.dump());
  ::testing::internal::CaptureStderr();
  const int code = RunTool({"eval-detections", "--gt", (dir / "gt.json").string(), "--dt",
                            (dir / "dt.json").string(), "--out", (dir / "results.json").string(),
                            "--pr-curves", (dir / "pr").string()});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("image_id 12345 is not in the ground truth"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir / "results.json"));
  EXPECT_FALSE(fs::exists(dir / "pr"));
  fs::remove_all(dir);
}

// Two fruit; detections by score: A on fruit 1 (0.9), B on fruit 1 again (0.8, a duplicate),
// C on fruit 2 (0.7), D on nothing (0.6), E on fruit 2 again but below the threshold (0.2).
TEST(DuplicateRateTest, CountsSecondBoxesOnAFruitAlreadyTaken) {
  CocoGroundTruth gt;
  gt.image_ids = {1};
  GroundTruthBox a, b;
  a.id = 1, a.image_id = 1, a.bbox = {10, 10, 30, 30};
  b.id = 2, b.image_id = 1, b.bbox = {50, 50, 70, 70};
  gt.annotations = {a, b};
  const std::vector<Detection> dt = {{1, 1, {11, 10, 30, 31}, 0.9},
                                     {1, 1, {10, 12, 31, 30}, 0.8},
                                     {1, 1, {50, 50, 70, 70}, 0.7},
                                     {1, 1, {100, 100, 120, 120}, 0.6},
                                     {1, 1, {51, 51, 70, 70}, 0.2}};
  const DuplicateCount at03 = CountDuplicates(gt, dt, 0.3);
  EXPECT_EQ(at03.detections, 4);
  EXPECT_EQ(at03.duplicates, 1);
  EXPECT_DOUBLE_EQ(at03.Rate(), 0.25);
  EXPECT_EQ(CountDuplicates(gt, dt, 0.0).duplicates, 2);  // E counts once the threshold admits it
}

}  // namespace
}  // namespace ffd::eval
