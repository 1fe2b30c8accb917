// Any ONNX detector a user brings (an exported YOLO, FFD's own export), run through OpenCV's dnn
// module on the CPU, with its input and output layout declared in a small config
// (detector_config.h; keys in docs/detector.md, "The onnx detector"). Images of another size than
// the network's input are letterboxed into it (detector.h, FitLetterbox) and the boxes mapped back.
// OpenCV stays behind a pimpl, out of this header.
#ifndef FFD_DETECTOR_ONNX_DETECTOR_H_
#define FFD_DETECTOR_ONNX_DETECTOR_H_

#include <memory>
#include <string>
#include <vector>

#include "detector/detector.h"
#include "detector/onnx_layouts.h"

namespace ffd::detector {

struct OnnxDetectorConfig {
  std::string model;                         // .onnx file; empty: DetectorSpec::weights
  OutputLayout layout = OutputLayout::kFfd;  // layout = ffd | yolov5 | yolov8
  int input_width = 0;                       // px; 0: the size the model declares
  int input_height = 0;                      // px
  double input_scale = 1.0;                  // input = (pixel - mean) * scale, pixel in 0..255
  std::vector<double> input_mean{0, 0, 0};   // per channel, in the model's channel order
  bool bgr = false;                          // channel_order = rgb | bgr
  int class_index = -1;                      // YOLO: -1 best class, k: class k only
  float nms_iou = 0.45f;                     // YOLO: greedy NMS IoU; 0 turns it off
  int threads = 0;                           // cv::setNumThreads; 0 keeps OpenCV's default
};

// Parses DetectorSpec::config (a file or inline "k=v;k=v"); unknown keys and bad values throw
// std::invalid_argument naming file, key and value.
OnnxDetectorConfig ParseOnnxDetectorConfig(const std::string& config);

class OnnxDetector : public Detector {
 public:
  // Reads `onnx_path`. Throws std::invalid_argument naming the file when it does not exist or its
  // declared input size differs from the config's, std::runtime_error when it is truncated or
  // not ONNX, OpenCV cannot import or run it, or its outputs do not fit the layout.
  OnnxDetector(const std::string& onnx_path, const OnnxDetectorConfig& config,
               float score_threshold);
  // The same from serialised ONNX in memory; `source` names it in errors, `name` is name().
  OnnxDetector(const std::string& bytes, const std::string& source,
               const OnnxDetectorConfig& config, float score_threshold, std::string name);
  ~OnnxDetector() override;

  std::string name() const override { return name_; }
  int input_width() const;
  int input_height() const;

 protected:
  std::vector<Detection> DetectImpl(const Image& image) override;

 private:
  void Init(const std::string& bytes, const std::string& source);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  OnnxDetectorConfig config_;
  float score_threshold_;
  std::string name_;
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_ONNX_DETECTOR_H_
