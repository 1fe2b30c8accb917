#include "detector/onnx_detector.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "detector/detector_config.h"
#include "detector/onnx_proto.h"

namespace ffd::detector {
namespace {

// cv::Exception's what() spans lines and source paths; its message and function suffice.
std::string OneLine(const cv::Exception& e) {
  std::string msg = e.err + (e.func.empty() ? "" : " (in " + e.func + ")");
  for (char& c : msg) {
    if (c == '\n') c = ' ';
  }
  return msg;
}

std::string Dims(const std::vector<int64_t>& dims) {
  std::string s = "[";
  for (size_t i = 0; i < dims.size(); ++i) {
    s += (i ? ", " : "") + (dims[i] < 0 ? std::string("?") : std::to_string(dims[i]));
  }
  return s + "]";
}

std::string MatDims(const cv::Mat& m) {
  std::vector<int64_t> dims;
  for (int i = 0; i < m.dims; ++i) dims.push_back(m.size[i]);
  return Dims(dims);
}

}  // namespace

OnnxDetectorConfig ParseOnnxDetectorConfig(const std::string& config) {
  static const std::vector<std::string> kKeys = {
      "model",      "layout",        "input_width", "input_height", "input_scale",
      "input_mean", "channel_order", "class_index", "nms_iou",      "threads"};
  OnnxDetectorConfig c;
  for (const ConfigEntry& e : ReadDetectorConfig(config)) {
    if (e.key == "model") {
      c.model = e.value;
    } else if (e.key == "layout") {
      c.layout = ParseOutputLayout(ConfigChoice(e, {"ffd", "yolov5", "yolov8"}));
    } else if (e.key == "input_width") {
      c.input_width = ConfigInt(e, 1, 8192);
    } else if (e.key == "input_height") {
      c.input_height = ConfigInt(e, 1, 8192);
    } else if (e.key == "input_scale") {
      c.input_scale = ConfigDouble(e, 1e-9, 1e9);
    } else if (e.key == "input_mean") {
      c.input_mean = ConfigDoubles(e, 3);
    } else if (e.key == "channel_order") {
      c.bgr = ConfigChoice(e, {"rgb", "bgr"}) == "bgr";
    } else if (e.key == "class_index") {
      c.class_index = ConfigInt(e, -1, 100000);
    } else if (e.key == "nms_iou") {
      c.nms_iou = static_cast<float>(ConfigDouble(e, 0, 1));
    } else if (e.key == "threads") {
      c.threads = ConfigInt(e, 0, 1024);
    } else {
      ThrowUnknownKey(e, "onnx", kKeys);
    }
  }
  return c;
}

struct OnnxDetector::Impl {
  cv::dnn::Net net;
  std::vector<std::string> output_names;  // ffd: scores, boxes; YOLO: the one output
  int width = 0, height = 0;              // network input, px
  std::string source;
};

OnnxDetector::OnnxDetector(const std::string& onnx_path, const OnnxDetectorConfig& config,
                           float score_threshold)
    : impl_(std::make_unique<Impl>()),
      config_(config),
      score_threshold_(score_threshold),
      name_("onnx") {
  if (onnx_path.empty()) {
    throw std::invalid_argument(
        "detector 'onnx': needs an ONNX file (weights, or config key model), none given");
  }
  if (!std::filesystem::is_regular_file(onnx_path)) {
    throw std::invalid_argument("detector 'onnx': ONNX file '" + onnx_path +
                                "' does not exist or is not a file");
  }
  std::ifstream in(onnx_path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  Init(bytes.str(), onnx_path);
}

OnnxDetector::OnnxDetector(const std::string& bytes, const std::string& source,
                           const OnnxDetectorConfig& config, float score_threshold,
                           std::string name)
    : impl_(std::make_unique<Impl>()),
      config_(config),
      score_threshold_(score_threshold),
      name_(std::move(name)) {
  Init(bytes, source);
}

OnnxDetector::~OnnxDetector() = default;

int OnnxDetector::input_width() const { return impl_->width; }
int OnnxDetector::input_height() const { return impl_->height; }

void OnnxDetector::Init(const std::string& bytes, const std::string& source) {
  const std::string who = "detector '" + name_ + "': ";
  impl_->source = source;
  // Our own reader first: a truncated file gets a clear error, and the declared input size is
  // checked against the config before OpenCV sees the model.
  const onnx::GraphInterface io = onnx::ReadGraphInterface(bytes, "ONNX file '" + source + "'");
  const std::vector<int64_t>& in_dims = io.inputs.front().dims;
  if (in_dims.size() != 4 || (in_dims[1] > 0 && in_dims[1] != 3)) {
    throw std::invalid_argument(who + "'" + source + "' input '" + io.inputs.front().name +
                                "' is " + Dims(in_dims) + "; expected [1, 3, H, W]");
  }
  const int declared_h = static_cast<int>(in_dims[2]), declared_w = static_cast<int>(in_dims[3]);
  impl_->width = config_.input_width > 0 ? config_.input_width : declared_w;
  impl_->height = config_.input_height > 0 ? config_.input_height : declared_h;
  if (impl_->width <= 0 || impl_->height <= 0) {
    throw std::invalid_argument(who + "'" + source + "' declares input " + Dims(in_dims) +
                                " with a free size; set input_width and input_height");
  }
  if ((declared_w > 0 && declared_w != impl_->width) ||
      (declared_h > 0 && declared_h != impl_->height)) {
    throw std::invalid_argument(
        who + "'" + source + "' expects input " + std::to_string(declared_w) + "x" +
        std::to_string(declared_h) + " (W x H), config says input_width = " +
        std::to_string(impl_->width) + ", input_height = " + std::to_string(impl_->height));
  }
  std::vector<std::string> outputs;
  for (const onnx::ValueInfo& v : io.outputs) outputs.push_back(v.name);
  if (config_.layout == OutputLayout::kFfd) {
    for (const char* needed : {"scores", "boxes"}) {
      if (std::find(outputs.begin(), outputs.end(), needed) == outputs.end()) {
        throw std::runtime_error(who + "'" + source + "' has no output '" + needed +
                                 "' (layout ffd needs 'scores' and 'boxes')");
      }
    }
    impl_->output_names = {"scores", "boxes"};
  } else {
    if (outputs.empty()) throw std::runtime_error(who + "'" + source + "' has no output");
    impl_->output_names = {outputs.front()};
  }

  if (config_.threads > 0) cv::setNumThreads(config_.threads);
  try {
    impl_->net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
    impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(who + "OpenCV cannot import '" + source + "': " + OneLine(e));
  }
  // One forward at load: shape errors show here, naming the file, not at the first frame.
  std::vector<cv::Mat> out;
  try {
    impl_->net.setInput(
        cv::Mat(std::vector<int>{1, 3, impl_->height, impl_->width}, CV_32F, cv::Scalar(0)));
    impl_->net.forward(out, impl_->output_names);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(who + "'" + source + "' does not run at input " +
                             std::to_string(impl_->width) + "x" + std::to_string(impl_->height) +
                             ": " + OneLine(e));
  }
  const std::string layout = OutputLayoutName(config_.layout);
  auto bad = [&](const cv::Mat& m, const std::string& expected) {
    return std::runtime_error(who + "'" + source + "' output is " + MatDims(m) + ", layout " +
                              layout + " expects " + expected);
  };
  if (config_.layout == OutputLayout::kFfd) {
    if (out[1].total() != 4 * out[0].total())
      throw bad(out[1], "boxes [1, N, 4] beside scores [1, N]");
  } else if (out[0].dims != 3 || out[0].size[0] != 1 ||
             out[0].size[config_.layout == OutputLayout::kYolov5 ? 2 : 1] <
                 (config_.layout == OutputLayout::kYolov5 ? 5 : 4)) {
    throw bad(out[0], config_.layout == OutputLayout::kYolov5 ? "[1, N, 5 + C]" : "[1, 4 + C, N]");
  }
}

std::vector<Detection> OnnxDetector::DetectImpl(const Image& image) {
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb),
                    static_cast<size_t>(image.RowBytes()));
  cv::Mat input = rgb;
  if (config_.bgr) cv::cvtColor(rgb, input, cv::COLOR_RGB2BGR);
  const Letterbox fit = FitLetterbox(image.width, image.height, impl_->width, impl_->height);
  if (!fit.identity()) {
    cv::Mat scaled, boxed;
    cv::resize(input, scaled, cv::Size(fit.scaled_width, fit.scaled_height), 0, 0,
               cv::INTER_LINEAR);
    cv::copyMakeBorder(scaled, boxed, fit.offset_y,
                       impl_->height - fit.scaled_height - fit.offset_y, fit.offset_x,
                       impl_->width - fit.scaled_width - fit.offset_x, cv::BORDER_CONSTANT,
                       cv::Scalar::all(kLetterboxGrey));
    input = boxed;
  }
  const cv::Mat blob = cv::dnn::blobFromImage(
      input, config_.input_scale, cv::Size(),
      cv::Scalar(config_.input_mean[0], config_.input_mean[1], config_.input_mean[2]),
      /*swapRB=*/false, /*crop=*/false, CV_32F);
  impl_->net.setInput(blob);
  std::vector<cv::Mat> out;
  impl_->net.forward(out, impl_->output_names);

  std::vector<Detection> detections;
  switch (config_.layout) {
    case OutputLayout::kFfd:
      detections = DecodeFfdOutputs(out[0].ptr<float>(), out[1].ptr<float>(),
                                    static_cast<int>(out[0].total()), score_threshold_);
      break;
    case OutputLayout::kYolov5:
      detections = DecodeYolov5(out[0].ptr<float>(), out[0].size[1], out[0].size[2],
                                config_.class_index, score_threshold_);
      break;
    case OutputLayout::kYolov8:
      detections = DecodeYolov8(out[0].ptr<float>(), out[0].size[1], out[0].size[2],
                                config_.class_index, score_threshold_);
      break;
  }
  if (config_.layout != OutputLayout::kFfd && config_.nms_iou > 0) {
    detections = SuppressOverlaps(std::move(detections), config_.nms_iou);
  }
  return FromLetterbox(std::move(detections), fit);
}

}  // namespace ffd::detector
