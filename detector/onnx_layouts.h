// Output layouts the `onnx` detector understands, decoded from raw float outputs to boxes in the
// network's input pixels (no OpenCV, no LibTorch):
//   ffd     scores [1, N] (fruit probability) and boxes [1, N, 4] x0 y0 x1 y1 px (onnx_export.h)
//   yolov5  one output [1, N, 5 + C]: cx cy w h px, objectness, C class probabilities;
//           score = objectness * class probability
//   yolov8  one output [1, 4 + C, N]: cx cy w h px, C class probabilities (no objectness)
// class_index -1 takes each box's best class, k >= 0 only class k's score.
#ifndef FFD_DETECTOR_ONNX_LAYOUTS_H_
#define FFD_DETECTOR_ONNX_LAYOUTS_H_

#include <string>
#include <vector>

#include "common/box.h"

namespace ffd::detector {

enum class OutputLayout { kFfd, kYolov5, kYolov8 };

// "ffd" | "yolov5" | "yolov8".
OutputLayout ParseOutputLayout(const std::string& name);
std::string OutputLayoutName(OutputLayout layout);

// Every query with score >= threshold, in query order.
std::vector<Detection> DecodeFfdOutputs(const float* scores, const float* boxes, int count,
                                        float threshold);
// `rows` boxes of `row_size` = 5 + C floats each.
std::vector<Detection> DecodeYolov5(const float* data, int rows, int row_size, int class_index,
                                    float threshold);
// `channels` = 4 + C rows of `count` floats each (channel-major).
std::vector<Detection> DecodeYolov8(const float* data, int channels, int count, int class_index,
                                    float threshold);

// Greedy NMS (highest score first, drop boxes with IoU > iou against a kept one). Only for YOLO
// layouts: FFD's path never suppresses.
std::vector<Detection> SuppressOverlaps(std::vector<Detection> detections, float iou);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_ONNX_LAYOUTS_H_
