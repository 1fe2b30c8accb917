// ONNX export and the onnx detector: the exported graph, read back by OpenCV's dnn module,
// matches LibTorch (batch norm folded from random running statistics, every tile size and both
// CCGC gates); an `onnx` detector on FFD's export gives FFD's boxes; files that cannot be used
// give errors naming them; the protobuf reader and the YOLO layouts.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/dnn.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/file_io.h"
#include "detector/model.h"
#include "detector/onnx_detector.h"
#include "detector/onnx_export.h"
#include "detector/onnx_layouts.h"
#include "detector/onnx_proto.h"
#include "detector/registry.h"
#include "detector/safetensors.h"

namespace ffd::detector {
namespace {

std::string TempPath(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/ffd_onnx_test_" +
                          std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

// A small FFD whose image is a whole number of 16, 32 and 64 px tiles.
ModelConfig SmallConfig(int tile, const std::string& gate, const std::string& downsample = "conv") {
  ModelConfig c;
  c.downsample = downsample;
  c.image_width = 192;
  c.image_height = 128;
  c.backbone_layers = {1, 1, 2, 1, 2};
  c.backbone_channels = {8, 8, 16, 16, 32};
  c.tile_size = tile;
  c.queries_per_tile = 3;
  c.query_dim = 8;
  c.lor_repeats = 2;
  c.ccgc_gate = gate;
  return c;
}

// Seeded random weights with batch-norm statistics far from identity (so folding is exercised).
// Convolutions get He-normal weights so activations stay O(1) through the backbone (with the
// default initialisation they shrink until the random running means dominate and every query
// looks alike), and the heads are scaled so scores and boxes spread widely. The softmax gate
// divides the features by about N_g * d per LOR repeat; the heads make up for it.
std::string WriteRandomModel(const ModelConfig& config, const std::string& name, int seed) {
  torch::manual_seed(seed);
  FfdModel model(config);
  torch::NoGradGuard no_grad;
  for (auto& b : model->named_buffers()) {
    if (b.key().find("running_mean") != std::string::npos) b.value().uniform_(-0.5, 0.5);
    if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.3, 2.0);
  }
  const double gate_gain =
      config.ccgc_gate == "softmax"
          ? std::pow(config.queries_per_tile * config.query_dim, config.lor_repeats)
          : 1.0;
  for (auto& p : model->named_parameters()) {
    const std::string& k = p.key();
    torch::Tensor v = p.value();
    const bool bn = k.rfind("backbone.", 0) == 0 && v.dim() == 1;
    if (v.dim() == 4) v.normal_(0, std::sqrt(2.0 / (v.numel() / v.size(0))));
    if (bn && k.find(".weight") != std::string::npos) v.uniform_(0.5, 1.5);
    if (bn && k.find(".bias") != std::string::npos) v.uniform_(-0.3, 0.3);
    if (k == "ffn_c.weight") v.normal_(0, 2.0 * std::sqrt(gate_gain));
    if (k == "ffn_c.bias") v.zero_();  // scores around 0.5, where the sigmoid is steepest
    if (k == "ffn_b.0.weight") v.normal_(0, 0.3 * gate_gain);
    if (k.rfind("ffn_b.", 0) == 0 && k != "ffn_b.0.weight" && v.dim() == 2) v.normal_(0, 0.3);
  }
  const std::string path = TempPath(name);
  SaveModel(path, model);
  return path;
}

// A seeded RGB image, H x W x 3: smooth waves of varying frequency per channel plus noise. Pure
// noise would not do: after the backbone's max-pools every tile of an i.i.d. noise image looks
// alike, so the outputs would hardly vary across queries.
std::vector<uint8_t> RandomImage(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> phase(0, 6.283f), noise(-20, 20);
  float px[3], py[3];
  for (int c = 0; c < 3; ++c) px[c] = phase(rng), py[c] = phase(rng);
  std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float fx = 0.01f * (c + 1) * (1.0f + x / 64.0f);  // frequency grows to the right
        const float v =
            128 + 90 * std::sin(fx * x + px[c]) * std::cos(0.03f * y + py[c]) + noise(rng);
        rgb[(static_cast<size_t>(y) * width + x) * 3 + c] =
            static_cast<uint8_t>(std::clamp(v, 0.0f, 255.0f));
      }
    }
  }
  return rgb;
}

struct Reference {
  torch::Tensor scores;  // [Nq]
  torch::Tensor boxes;   // [Nq, 4] x0 y0 x1 y1 px
};

Reference LibTorchReference(const std::string& weights, const std::vector<uint8_t>& rgb) {
  FfdModel model = LoadModel(weights);
  model->eval();
  torch::NoGradGuard no_grad;
  const ModelConfig& c = model->config();
  const torch::Tensor image = torch::from_blob(
      const_cast<uint8_t*>(rgb.data()), {1, c.image_height, c.image_width, 3}, torch::kUInt8);
  const ModelOutput out = model->forward(PreprocessImages(image));
  return {torch::softmax(out.logits, 2).select(2, kFruitClass)[0],
          DecodeBoxes(out.boxes, c.Layout())[0]};
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// [1, 3, H, W] float 0..255 from H x W x 3 RGB bytes.
cv::Mat ToBlob(const std::vector<uint8_t>& rgb, int width, int height) {
  cv::Mat blob(std::vector<int>{1, 3, height, width}, CV_32F);
  float* p = blob.ptr<float>();
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < width * height; ++i) *p++ = rgb[static_cast<size_t>(i) * 3 + c];
  }
  return blob;
}

struct ExportCase {
  int tile;
  const char* gate;
  const char* downsample;
};

void PrintTo(const ExportCase& c, std::ostream* os) {
  *os << "tile " << c.tile << ", " << c.gate << ", downsample " << c.downsample;
}

class OnnxExportMatchTest : public ::testing::TestWithParam<ExportCase> {};

TEST_P(OnnxExportMatchTest, OpenCvDnnMatchesLibTorch) {
  const ExportCase param = GetParam();
  const ModelConfig config = SmallConfig(param.tile, param.gate, param.downsample);
  const std::string weights = WriteRandomModel(config, "match.safetensors", 7 + param.tile);
  const std::string bytes = ExportFfdOnnx(weights);
  const std::vector<uint8_t> rgb = RandomImage(config.image_width, config.image_height, 3);
  const Reference ref = LibTorchReference(weights, rgb);

  cv::dnn::Net net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  net.setInput(ToBlob(rgb, config.image_width, config.image_height));
  std::vector<cv::Mat> out;
  net.forward(out, std::vector<std::string>{"scores", "boxes"});
  const int nq = config.Layout().NumQueries();
  ASSERT_EQ(out[0].total(), static_cast<size_t>(nq));
  ASSERT_EQ(out[1].total(), static_cast<size_t>(nq) * 4);

  auto s = ref.scores.accessor<float, 1>();
  auto b = ref.boxes.accessor<float, 2>();
  float min_score = 1, max_score = 0, max_score_err = 0, max_box_err = 0;
  for (int q = 0; q < nq; ++q) {
    min_score = std::min(min_score, s[q]);
    max_score = std::max(max_score, s[q]);
    max_score_err = std::max(max_score_err, std::abs(out[0].ptr<float>()[q] - s[q]));
    for (int k = 0; k < 4; ++k) {
      // Float32 through ~15 layers in two runtimes: relative 1e-4 of the coordinate, plus 1e-3 px.
      const float err = std::abs(out[1].ptr<float>()[4 * q + k] - b[q][k]);
      max_box_err = std::max(max_box_err, err / (1e-3f + 1e-4f * std::abs(b[q][k])));
    }
  }
  EXPECT_LT(max_score_err, 1e-4f);
  EXPECT_LT(max_box_err, 1.0f) << "largest error in units of the tolerance";
  EXPECT_GT(max_score - min_score, 0.05f) << "scores too uniform to test the class layer";
  const float box_spread = (ref.boxes.max() - ref.boxes.min()).item<float>();
  EXPECT_GT(box_spread, 50.0f) << "boxes too uniform to test the box layers";
  std::filesystem::remove(weights);
}

INSTANTIATE_TEST_SUITE_P(
    TilesAndGates, OnnxExportMatchTest,
    ::testing::Values(ExportCase{32, "sigmoid", "conv"}, ExportCase{16, "sigmoid", "conv"},
                      ExportCase{64, "sigmoid", "conv"}, ExportCase{32, "softmax", "conv"},
                      ExportCase{32, "sigmoid", "pool"}, ExportCase{64, "sigmoid", "pool"}),
    [](const ::testing::TestParamInfo<ExportCase>& case_info) {
      return "tile" + std::to_string(case_info.param.tile) + "_" + case_info.param.gate + "_" +
             case_info.param.downsample;
    });

TEST(OnnxExportTest, FoldingUsesTheRunningStatistics) {
  // The same weights with batch-norm statistics reset give other outputs: the export reads them.
  const ModelConfig config = SmallConfig(32, "sigmoid");
  const std::string a = WriteRandomModel(config, "stats.safetensors", 11);
  FfdModel model = LoadModel(a);
  {
    torch::NoGradGuard no_grad;
    for (auto& buf : model->named_buffers()) {
      if (buf.key().find("running_mean") != std::string::npos) buf.value().zero_();
      if (buf.key().find("running_var") != std::string::npos) buf.value().fill_(1);
    }
  }
  const std::string b = TempPath("reset.safetensors");
  SaveModel(b, model);
  EXPECT_NE(ExportFfdOnnx(a), ExportFfdOnnx(b));
  const std::vector<uint8_t> rgb = RandomImage(config.image_width, config.image_height, 5);
  const Reference ra = LibTorchReference(a, rgb), rb = LibTorchReference(b, rgb);
  EXPECT_GT((ra.boxes - rb.boxes).abs().max().item<float>(), 0.1f);  // px
  EXPECT_GT((ra.scores - rb.scores).abs().max().item<float>(), 1e-2f);
}

TEST(OnnxExportTest, DeclaresImagesScoresAndBoxes) {
  const ModelConfig config = SmallConfig(32, "sigmoid");
  const std::string weights = WriteRandomModel(config, "io.safetensors", 1);
  const onnx::GraphInterface io = onnx::ReadGraphInterface(ExportFfdOnnx(weights), "export");
  const int64_t nq = config.Layout().NumQueries();
  ASSERT_EQ(io.inputs.size(), 1u);
  EXPECT_EQ(io.inputs[0].name, "images");
  EXPECT_EQ(io.inputs[0].dims, (std::vector<int64_t>{1, 3, 128, 192}));
  ASSERT_EQ(io.outputs.size(), 2u);
  EXPECT_EQ(io.outputs[0].name, "scores");
  EXPECT_EQ(io.outputs[0].dims, (std::vector<int64_t>{1, nq}));
  EXPECT_EQ(io.outputs[1].name, "boxes");
  EXPECT_EQ(io.outputs[1].dims, (std::vector<int64_t>{1, nq, 4}));
}

TEST(OnnxExportTest, MissingAndCorruptWeightsNameTheFile) {
  const std::string missing = TempPath("missing.safetensors");
  try {
    ExportFfdOnnx(missing);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string weights = WriteRandomModel(SmallConfig(32, "sigmoid"), "c.safetensors", 2);
  const std::string bytes = ReadFile(weights);
  std::ofstream(weights, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  try {
    ExportFfdOnnx(weights);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(weights), std::string::npos) << e.what();
  }
}

TEST(OnnxExportTest, WritesAtomically) {
  const std::string weights = WriteRandomModel(SmallConfig(32, "sigmoid"), "w.safetensors", 3);
  const std::string out = TempPath("atomic.onnx");
  WriteFfdOnnx(weights, out);
  EXPECT_EQ(ReadFile(out), ExportFfdOnnx(weights));
  for (const auto& entry : std::filesystem::directory_iterator(TempPath(""))) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  EXPECT_THROW(WriteFileAtomic(TempPath("no_such_dir/x.onnx"), "x"), std::runtime_error);
}

TEST(OnnxDetectorTest, FfdExportGivesFfdBoxes) {
  const ModelConfig config = SmallConfig(32, "sigmoid");
  const std::string weights = WriteRandomModel(config, "det.safetensors", 4);
  const std::string onnx_path = TempPath("det.onnx");
  WriteFfdOnnx(weights, onnx_path);
  const std::vector<uint8_t> rgb = RandomImage(config.image_width, config.image_height, 9);
  const Image image{rgb.data(), config.image_width, config.image_height};
  const float threshold = 0.0f;  // every query: the comparison does not hinge on the threshold
  const std::vector<Detection> expected =
      MakeDetector({"ffd", weights, threshold, "backend=libtorch"})->Detect(image);
  for (const DetectorSpec& spec : {DetectorSpec{"onnx", onnx_path, threshold, "layout=ffd"},
                                   DetectorSpec{"ffd", weights, threshold, "backend=dnn"}}) {
    SCOPED_TRACE(spec.name);
    const std::vector<Detection> got = MakeDetector(spec)->Detect(image);
    ASSERT_EQ(got.size(), expected.size());
    ASSERT_FALSE(got.empty());
    for (size_t i = 0; i < got.size(); ++i) {  // both clip to the image, in query order
      EXPECT_NEAR(got[i].score, expected[i].score, 1e-4);
      EXPECT_NEAR(got[i].box.x0, expected[i].box.x0, 1e-2);
      EXPECT_NEAR(got[i].box.y0, expected[i].box.y0, 1e-2);
      EXPECT_NEAR(got[i].box.x1, expected[i].box.x1, 1e-2);
      EXPECT_NEAR(got[i].box.y1, expected[i].box.y1, 1e-2);
    }
  }
}

std::string ErrorOf(const DetectorSpec& spec) {
  try {
    MakeDetector(spec);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxDetectorTest, MissingTruncatedAndMisSizedFilesGiveClearErrors) {
  const std::string missing = TempPath("missing.onnx");
  EXPECT_EQ(ErrorOf({"onnx", missing, 0.5f, "layout=ffd"}),
            "detector 'onnx': ONNX file '" + missing + "' does not exist or is not a file");

  const std::string weights = WriteRandomModel(SmallConfig(32, "sigmoid"), "e.safetensors", 5);
  const std::string bytes = ExportFfdOnnx(weights);
  const std::string truncated = TempPath("truncated.onnx");
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  const std::string error = ErrorOf({"onnx", truncated, 0.5f, ""});
  EXPECT_EQ(error.find("ONNX file '" + truncated + "': not a valid ONNX file (truncated"), 0u)
      << error;

  const std::string good = TempPath("good.onnx");
  WriteFileAtomic(good, bytes);
  EXPECT_EQ(ErrorOf({"onnx", good, 0.5f, "input_width=320;input_height=256"}),
            "detector 'onnx': '" + good +
                "' expects input 192x128 (W x H), config says input_width = 320, input_height = "
                "256");
  EXPECT_EQ(ErrorOf({"onnx", good, 0.5f, "layout=yolo"}),
            "config 'layout=yolo': layout = 'yolo': expected one of ffd, yolov5, yolov8");
  EXPECT_EQ(ErrorOf({"onnx", good, 0.5f, "nms=0.5"}).find("config 'nms=0.5': unknown key 'nms'"),
            0u);
  // The FFD export has two outputs, not one [1, N, 5 + C].
  EXPECT_NE(ErrorOf({"onnx", good, 0.5f, "layout=yolov5"}).find("layout yolov5 expects"),
            std::string::npos);
}

// The declared input size allocates the input buffer of every call: bounded before it is used.
TEST(OnnxDetectorTest, AHugeDeclaredInputIsRefused) {
  onnx::Model m;
  m.inputs = {{"images", {1, 3, 1000000, 1000000}}};
  m.outputs = {{"scores", {1, 10}}, {"boxes", {1, 10, 4}}};
  m.nodes.push_back({"Relu", {"images"}, {"scores"}, {}, "relu"});
  const std::string path = TempPath("huge.onnx");
  WriteFileAtomic(path, onnx::Serialize(m));
  EXPECT_NE(ErrorOf({"onnx", path, 0.5f, "layout=ffd"}).find("H, W <= 8192"), std::string::npos)
      << ErrorOf({"onnx", path, 0.5f, "layout=ffd"});
}

TEST(OnnxDetectorTest, ConfigFileAndInlineTextAgree) {
  const std::string path = TempPath("onnx.yaml");
  std::ofstream(path) << "# a YOLOv8 export\nlayout: yolov8\ninput_width: 640\n"
                         "input_height: 640\ninput_scale: 0.00392156862745098\n"
                         "channel_order: bgr\nclass_index: 2  # COCO car\nnms_iou: 0.5\n";
  const OnnxDetectorConfig a = ParseOnnxDetectorConfig(path);
  const OnnxDetectorConfig b = ParseOnnxDetectorConfig(
      "layout=yolov8;input_width=640;input_height=640;input_scale=0.00392156862745098;"
      "channel_order=bgr;class_index=2;nms_iou=0.5");
  for (const OnnxDetectorConfig& c : {a, b}) {
    EXPECT_EQ(c.layout, OutputLayout::kYolov8);
    EXPECT_EQ(c.input_width, 640);
    EXPECT_EQ(c.input_height, 640);
    EXPECT_DOUBLE_EQ(c.input_scale, 1.0 / 255.0);
    EXPECT_TRUE(c.bgr);
    EXPECT_EQ(c.class_index, 2);
    EXPECT_FLOAT_EQ(c.nms_iou, 0.5f);
  }
  std::ofstream(path) << "layout: yolov8\ninput_width: -3\n";
  try {
    ParseOnnxDetectorConfig(path);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 (path + ":2: input_width = '-3': expected an integer in [1, 8192]").c_str());
  }
}

TEST(OnnxLayoutsTest, DecodesYolov5AndYolov8) {
  // Two boxes, two classes: cx cy w h (obj) p0 p1.
  const std::vector<float> v5 = {50, 40, 20, 10, 0.9f, 0.2f, 0.8f,  //
                                 10, 10, 4,  4,  0.5f, 0.9f, 0.1f};
  std::vector<Detection> d = DecodeYolov5(v5.data(), 2, 7, -1, 0.4f);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FLOAT_EQ(d[0].score, 0.9f * 0.8f);
  EXPECT_FLOAT_EQ(d[0].box.x0, 40);
  EXPECT_FLOAT_EQ(d[0].box.y0, 35);
  EXPECT_FLOAT_EQ(d[0].box.x1, 60);
  EXPECT_FLOAT_EQ(d[0].box.y1, 45);
  EXPECT_FLOAT_EQ(d[1].score, 0.45f);
  d = DecodeYolov5(v5.data(), 2, 7, 1, 0.4f);  // class 1 only: the second box scores 0.05
  ASSERT_EQ(d.size(), 1u);
  EXPECT_FLOAT_EQ(d[0].score, 0.72f);

  // The same boxes channel-major, no objectness: [4 + 2, 2].
  const std::vector<float> v8 = {50, 10, 40, 10, 20, 4, 10, 4, 0.2f, 0.9f, 0.8f, 0.1f};
  d = DecodeYolov8(v8.data(), 6, 2, -1, 0.5f);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FLOAT_EQ(d[0].score, 0.8f);
  EXPECT_FLOAT_EQ(d[0].box.x1, 60);
  EXPECT_FLOAT_EQ(d[1].score, 0.9f);
  EXPECT_FLOAT_EQ(d[1].box.y0, 8);
  EXPECT_TRUE(DecodeYolov8(v8.data(), 6, 2, 0, 0.95f).empty());
}

TEST(OnnxLayoutsTest, SuppressOverlapsKeepsTheBestOfEachCluster) {
  const std::vector<Detection> d = {{{0, 0, 10, 10}, 0.6f},
                                    {{1, 0, 11, 10}, 0.9f},  // IoU 0.82 with the first
                                    {{20, 20, 30, 30}, 0.5f}};
  const std::vector<Detection> kept = SuppressOverlaps(d, 0.5f);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_FLOAT_EQ(kept[1].score, 0.5f);
  EXPECT_EQ(SuppressOverlaps(d, 0.9f).size(), 3u);
}

TEST(OnnxProtoTest, ReadsBackWhatItWrites) {
  onnx::Model m;
  m.inputs = {{"x", {1, 3, 8, 8}}};
  m.outputs = {{"y", {1, 3, 8, 8}}};
  m.initializers.push_back({"x_init_is_not_an_input", {1}, {1.f}, {}, false});
  m.inputs.push_back({"x_init_is_not_an_input", {1}});
  m.nodes.push_back({"Relu", {"x"}, {"y"}, {onnx::Attribute::Int("neg", -1)}, "relu"});
  const std::string bytes = onnx::Serialize(m);
  const onnx::GraphInterface io = onnx::ReadGraphInterface(bytes, "mem");
  ASSERT_EQ(io.inputs.size(), 1u);
  EXPECT_EQ(io.inputs[0].name, "x");
  EXPECT_EQ(io.inputs[0].dims, (std::vector<int64_t>{1, 3, 8, 8}));
  ASSERT_EQ(io.outputs.size(), 1u);
  EXPECT_EQ(io.outputs[0].name, "y");
  for (size_t cut : {size_t{1}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW(onnx::ReadGraphInterface(bytes.substr(0, cut), "mem"), std::runtime_error) << cut;
  }
  EXPECT_THROW(onnx::ReadGraphInterface("", "mem"), std::runtime_error);
}

}  // namespace
}  // namespace ffd::detector
