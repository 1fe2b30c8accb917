// The Detector interface and registry: every registered detector on a synthetic frame, the oracle,
// the colour baseline, and the registry's and FFD's errors.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "detector/box_codec.h"
#include "detector/color_detector.h"
#include "detector/detector.h"
#include "detector/model.h"
#include "detector/onnx_export.h"
#include "detector/oracle_detector.h"
#include "detector/registry.h"
#include "detector/safetensors.h"

namespace ffd::detector {
namespace {

struct Disc {
  float cx, cy, r;  // px
  BoxF Bounds() const { return {cx - r, cy - r, cx + r, cy + r}; }
};

// A synthetic frame: foliage green background, red discs (a pixel is inside when its centre is).
struct Frame {
  int width = 320, height = 256;
  std::vector<uint8_t> rgb;
  Image View() const { return {rgb.data(), width, height}; }
};

Frame DrawFrame(const std::vector<Disc>& discs, int width = 320, int height = 256) {
  Frame f;
  f.width = width;
  f.height = height;
  f.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = &f.rgb[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = 40, p[1] = 130, p[2] = 45;  // foliage
      for (const Disc& d : discs) {
        const float dx = x + 0.5f - d.cx, dy = y + 0.5f - d.cy;
        if (dx * dx + dy * dy <= d.r * d.r) p[0] = 200, p[1] = 30, p[2] = 35;
      }
    }
  }
  return f;
}

std::string TempPath(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path().string() +
                          "/ffd_detector_interface_test_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

// Freshly initialised small FFD weights (64x64 input, so a 320x256 frame is resized).
std::string WriteFreshFfdWeights() {
  ModelConfig c;
  c.image_width = 64;
  c.image_height = 64;
  c.backbone_layers = {1, 1, 1, 1, 1};
  c.backbone_channels = {4, 4, 8, 8, 16};
  c.queries_per_tile = 3;
  c.query_dim = 8;
  c.lor_repeats = 1;
  torch::manual_seed(0);
  FfdModel model(c);
  const std::string path = TempPath("fresh_ffd.safetensors");
  SaveModel(path, model);
  return path;
}

bool Inside(const Box& b, int width, int height) {
  return b.x0 >= 0 && b.y0 >= 0 && b.x1 <= width && b.y1 <= height && b.x0 < b.x1 && b.y0 < b.y1;
}

TEST(DetectorRegistryTest, ListsTheBaselinesSorted) {
  const std::vector<std::string> names = RegisteredDetectors();
  EXPECT_EQ(names, (std::vector<std::string>{"color", "ffd", "onnx", "oracle"}));
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
}

TEST(DetectorRegistryTest, EveryDetectorReturnsBoxesInsideTheImage) {
  const std::vector<Disc> discs = {{100, 120, 20}, {230, 80, 14}};
  const Frame frame = DrawFrame(discs);
  const std::string weights = WriteFreshFfdWeights();
  const std::string onnx_path = TempPath("fresh_ffd.onnx");
  WriteFfdOnnx(weights, onnx_path);
  // ffd runs through both backends; onnx runs FFD's export.
  const std::vector<DetectorSpec> specs = {
      {"color", "", 0.0f, ""},
      {"ffd", weights, 0.0f, ""},  // an untrained FFD scores ~0.05: threshold 0 keeps every query
      {"ffd", weights, 0.0f, "backend=libtorch"},
      {"onnx", onnx_path, 0.0f, "layout=ffd"},
      {"oracle", "", 0.0f, ""}};
  std::vector<std::string> covered;
  for (const DetectorSpec& spec : specs) covered.push_back(spec.name);
  covered.erase(std::unique(covered.begin(), covered.end()), covered.end());
  EXPECT_EQ(covered, RegisteredDetectors());
  for (const DetectorSpec& spec : specs) {
    const std::string& name = spec.name;
    SCOPED_TRACE(name + " " + spec.config);
    std::unique_ptr<Detector> detector = MakeDetector(spec);
    ASSERT_NE(detector, nullptr);
    EXPECT_EQ(detector->name(), name);
    EXPECT_EQ(detector->uses_ground_truth(), name == "oracle");
    EXPECT_EQ(detector->last_latency_ms(), 0.0);
    if (auto* oracle = dynamic_cast<OracleDetector*>(detector.get())) {
      oracle->SetGroundTruth(
          {{discs[0].Bounds().Cast<double>(), 1.0}, {discs[1].Bounds().Cast<double>(), 1.0}});
    }
    const std::vector<Detection> detections = detector->Detect(frame.View());
    EXPECT_FALSE(detections.empty());
    for (const Detection& d : detections) {
      EXPECT_TRUE(Inside(d.box, frame.width, frame.height))
          << d.box.x0 << " " << d.box.y0 << " " << d.box.x1 << " " << d.box.y1;
      EXPECT_GE(d.score, 0.0f);
      EXPECT_LE(d.score, 1.0f);
    }
    EXPECT_GT(detector->last_latency_ms(), 0.0);
  }
  std::filesystem::remove(weights);
  std::filesystem::remove(onnx_path);
}

TEST(FfdDetectorTest, ReturnsEveryQueryAboveTheThresholdWithoutNms) {
  const std::string path = WriteFreshFfdWeights();
  const Frame frame = DrawFrame({{30, 30, 10}}, 64, 64);  // the model's input size: no resize
  const float threshold = 0.04f;  // about half of an untrained model's queries (scores ~0.05)
  std::unique_ptr<Detector> detector = MakeDetector({"ffd", path, threshold, "backend=libtorch"});
  const std::vector<Detection> got = detector->Detect(frame.View());

  FfdModel model = LoadModel(path);
  model->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor rgb =
      torch::from_blob(const_cast<uint8_t*>(frame.rgb.data()), {1, 64, 64, 3}, torch::kUInt8);
  const std::vector<Detection> expected = ClipToImage(
      DecodeDetections(model->forward(PreprocessImages(rgb)), model->config().Layout(), threshold)
          .at(0),
      64, 64);
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) {  // same model, same input: equal up to rounding
    EXPECT_NEAR(got[i].score, expected[i].score, 1e-6);
    EXPECT_NEAR(got[i].box.x0, expected[i].box.x0, 1e-4);
    EXPECT_NEAR(got[i].box.y1, expected[i].box.y1, 1e-4);
  }
  std::filesystem::remove(path);
}

TEST(LetterboxTest, FitsInsideKeepingAspectAndCentres) {
  const Letterbox same = FitLetterbox(320, 256, 320, 256);
  EXPECT_TRUE(same.identity());
  const Letterbox square = FitLetterbox(320, 320, 320, 256);  // a real_apples crop
  EXPECT_EQ(square.scaled_width, 256);
  EXPECT_EQ(square.scaled_height, 256);
  EXPECT_EQ(square.offset_x, 32);
  EXPECT_EQ(square.offset_y, 0);
  const Letterbox wide = FitLetterbox(640, 256, 320, 256);
  EXPECT_EQ(wide.scaled_width, 320);
  EXPECT_EQ(wide.scaled_height, 128);
  EXPECT_EQ(wide.offset_y, 64);
  // A box drawn on the input maps back to the same place in the caller's pixels.
  const std::vector<Detection> back =
      FromLetterbox({{{32.f + 80.f, 40.f, 32.f + 120.f, 100.f}, 0.9f}}, square);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FLOAT_EQ(back[0].box.x0, 100.f);
  EXPECT_FLOAT_EQ(back[0].box.y0, 50.f);
  EXPECT_FLOAT_EQ(back[0].box.x1, 150.f);
  EXPECT_FLOAT_EQ(back[0].box.y1, 125.f);
}

// FFD on an image of another size sees it letterboxed: a frame twice the input's size gives
// twice the boxes, and a frame of half the input's width gives the boxes of that frame pasted
// into the grey padding, shifted back. Both backends.
TEST(FfdDetectorTest, LetterboxesOtherSizesAndMapsBoxesBackExactly) {
  const std::string path = WriteFreshFfdWeights();  // 64x64 input
  for (const std::string backend : {"libtorch", "dnn"}) {
    SCOPED_TRACE(backend);
    std::unique_ptr<Detector> detector = MakeDetector({"ffd", path, 0.f, "backend=" + backend});
    const Frame small = DrawFrame({{30, 24, 9}, {12, 50, 6}}, 64, 64);
    Frame big;  // small, each pixel repeated 2x2: bilinear halving gives small back exactly
    big.width = big.height = 128;
    big.rgb.resize(128 * 128 * 3);
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x)
        for (int c = 0; c < 3; ++c)
          big.rgb[(y * 128 + x) * 3 + c] = small.rgb[((y / 2) * 64 + x / 2) * 3 + c];
    const std::vector<Detection> a = detector->Detect(small.View());
    const std::vector<Detection> b = detector->Detect(big.View());
    ASSERT_EQ(a.size(), b.size());
    ASSERT_FALSE(a.empty());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(b[i].score, a[i].score, 1e-5);
      EXPECT_NEAR(b[i].box.x0, 2 * a[i].box.x0, 2e-3);
      EXPECT_NEAR(b[i].box.y1, 2 * a[i].box.y1, 2e-3);
    }
    Frame half;  // 32x64: letterboxed at scale 1 with 16 px of grey each side
    half.width = 32;
    half.height = 64;
    Frame padded = DrawFrame({}, 64, 64);
    for (uint8_t& v : padded.rgb) v = kLetterboxGrey;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 32; ++x)
        for (int c = 0; c < 3; ++c) {
          const uint8_t v = small.rgb[(y * 64 + x + 16) * 3 + c];
          half.rgb.push_back(v);
          padded.rgb[(y * 64 + x + 16) * 3 + c] = v;
        }
    const std::vector<Detection> h = detector->Detect(half.View());
    const std::vector<Detection> p = ClipToImage(
        [&] {
          std::vector<Detection> d = detector->Detect(padded.View());
          for (Detection& x : d) x.box.x0 -= 16, x.box.x1 -= 16;
          return d;
        }(),
        32, 64);
    ASSERT_EQ(h.size(), p.size());
    for (size_t i = 0; i < h.size(); ++i) {
      EXPECT_NEAR(h[i].score, p[i].score, 1e-6);
      EXPECT_NEAR(h[i].box.x0, p[i].box.x0, 1e-4);
      EXPECT_NEAR(h[i].box.x1, p[i].box.x1, 1e-4);
    }
  }
  std::filesystem::remove(path);
}

TEST(DetectorRegistryTest, UnknownNameListsTheRegisteredOnes) {
  try {
    MakeDetector({"yolo", "", 0.5f, ""});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown detector 'yolo'; registered: color, ffd, onnx, oracle");
  }
}

TEST(DetectorRegistryTest, MissingFfdWeightsNameThePath) {
  const std::string path = TempPath("does_not_exist.safetensors");
  try {
    MakeDetector({"ffd", path, 0.5f, ""});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeDetector({"ffd", "", 0.5f, ""}), std::invalid_argument);
}

TEST(DetectorRegistryTest, UnsupportedConfigFileIsAnError) {
  EXPECT_THROW(MakeDetector({"color", "", 0.5f, "color.cfg"}), std::invalid_argument);
}

TEST(DetectorRegistryTest, FfdConfigErrorsNameKeyAndValue) {
  const std::string path = WriteFreshFfdWeights();
  try {
    MakeDetector({"ffd", path, 0.5f, "backend=cuda"});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "config 'backend=cuda': backend = 'cuda': expected one of dnn, libtorch");
  }
  try {
    MakeDetector({"ffd", path, 0.5f, "backend=dnn;thread=2"});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "config 'backend=dnn;thread=2': unknown key 'thread' for detector 'ffd'; valid "
                 "keys: backend, threads");
  }
  std::filesystem::remove(path);
}

TEST(OracleDetectorTest, ReproducesGroundTruthExactly) {
  const Frame frame = DrawFrame({});
  OracleDetector oracle;
  const std::vector<Detection> truth = {{{1.25f, 2.5f, 30.75f, 40.0f}, 1.0f},
                                        {{100.0f, 50.0f, 101.0f, 51.0f}, 0.5f}};
  oracle.SetGroundTruth(truth);
  const std::vector<Detection> got = oracle.Detect(frame.View());
  ASSERT_EQ(got.size(), truth.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].box.x0, truth[i].box.x0);
    EXPECT_EQ(got[i].box.y0, truth[i].box.y0);
    EXPECT_EQ(got[i].box.x1, truth[i].box.x1);
    EXPECT_EQ(got[i].box.y1, truth[i].box.y1);
    EXPECT_EQ(got[i].score, truth[i].score);
  }
  oracle.SetGroundTruth({});
  EXPECT_TRUE(oracle.Detect(frame.View()).empty());
  EXPECT_GT(oracle.last_latency_ms(), 0.0);
}

TEST(OracleDetectorTest, RecallConfigReturnsThatShareOfTheBoxes) {
  const Frame frame = DrawFrame({});
  std::unique_ptr<Detector> half = MakeDetector({"oracle", "", 0.5f, "recall=0.5"});
  auto* oracle = dynamic_cast<OracleDetector*>(half.get());
  ASSERT_NE(oracle, nullptr);
  const Detection box{{1, 2, 30, 40}, 1.0f};
  size_t returned = 0;
  for (int frame_index = 0; frame_index < 9; ++frame_index) {
    oracle->SetGroundTruth({box, box, box});  // 27 boxes in all
    returned += oracle->Detect(frame.View()).size();
  }
  EXPECT_EQ(returned, 13u);  // floor(27 * 0.5)
  try {
    MakeDetector({"oracle", "", 0.5f, "recall=1.5"});
    FAIL() << "recall 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recall = '1.5'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeDetector({"oracle", "", 0.5f, "precision=1"}), std::invalid_argument);
}

TEST(ColorDetectorTest, FindsARedDiscOnGreen) {
  const Disc disc{140.3f, 110.6f, 22.0f};
  const Frame frame = DrawFrame({disc});
  ColorDetector detector;
  const std::vector<Detection> detections = detector.Detect(frame.View());
  ASSERT_EQ(detections.size(), 1u);
  // Pixel quantisation alone costs < 1 px per side, IoU ~0.96 for a 44 px disc.
  EXPECT_GT(IoU(detections[0].box.Cast<float>(), disc.Bounds()), 0.8f);
  EXPECT_GT(detections[0].score, 0.8f);  // a full, saturated disc
}

TEST(ColorDetectorTest, FindsEachDiscAndNoFoliage) {
  const std::vector<Disc> discs = {{50, 50, 12}, {200, 60, 18}, {260, 200, 25}};
  const Frame frame = DrawFrame(discs);
  ColorDetector detector;
  const std::vector<Detection> detections = detector.Detect(frame.View());
  ASSERT_EQ(detections.size(), discs.size());
  for (const Disc& disc : discs) {
    float best = 0;
    for (const Detection& d : detections)
      best = std::max(best, IoU(d.box.Cast<float>(), disc.Bounds()));
    EXPECT_GT(best, 0.8f) << disc.cx << " " << disc.cy;
  }
  EXPECT_TRUE(detector.Detect(DrawFrame({}).View()).empty());
}

TEST(ColorDetectorTest, DropsBlobsBelowTheMinimumArea) {
  ColorDetectorConfig config;
  config.min_area_px = 2000;  // a 22 px disc has ~1520 px
  ColorDetector detector(config);
  EXPECT_TRUE(detector.Detect(DrawFrame({{100, 100, 22}}).View()).empty());
}

TEST(ColorDetectorTest, InvalidConfigNamesTheField) {
  ColorDetectorConfig config;
  config.bands[0].hue_max = 200;
  try {
    ColorDetector detector(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hue_max = 200"), std::string::npos) << e.what();
  }
}

TEST(DetectorTest, RejectsAnEmptyImage) {
  ColorDetector detector;
  EXPECT_THROW(detector.Detect(Image{}), std::invalid_argument);
}

TEST(DetectorTest, HonoursTheRowStride) {
  // The same frame with 16 padding bytes per row gives the same boxes.
  const Frame frame = DrawFrame({{120, 90, 20}});
  const int stride = frame.width * 3 + 16;
  std::vector<uint8_t> padded(static_cast<size_t>(stride) * frame.height, 0);
  for (int y = 0; y < frame.height; ++y) {
    std::copy_n(&frame.rgb[static_cast<size_t>(y) * frame.width * 3], frame.width * 3,
                &padded[static_cast<size_t>(y) * stride]);
  }
  ColorDetector detector;
  const std::vector<Detection> a = detector.Detect(frame.View());
  const std::vector<Detection> b =
      detector.Detect({padded.data(), frame.width, frame.height, stride});
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].box.x0, b[0].box.x0);
  EXPECT_EQ(a[0].box.y1, b[0].box.y1);
}

}  // namespace
}  // namespace ffd::detector
