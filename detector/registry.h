// The detector registry: one sorted list of named factories (STYLE.md, "registries that are
// lists"). MakeDetector of an unknown name throws, listing the registered ones.
//
//   color   ColorDetector: HSV colour thresholds + connected components (OpenCV), no weights
//   ffd     FfdDetector: the FFD network, weights from a safetensors file, run through OpenCV dnn
//           (BN-folded ONNX made in memory; default) or LibTorch eager (config backend=libtorch),
//           predictions thresholded by score only (no NMS)
//   onnx    OnnxDetector: any ONNX detector through OpenCV dnn, its layout (ffd, yolov5, yolov8)
//           declared in the config
//   oracle  OracleDetector: returns the ground truth eval hands it (uses_ground_truth() is true);
//           config recall=0.5 returns half of it
#ifndef FFD_DETECTOR_REGISTRY_H_
#define FFD_DETECTOR_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "detector/detector.h"

namespace ffd::detector {

struct DetectorSpec {
  std::string name;              // a registered name
  std::string weights;           // ffd: *.safetensors; onnx: *.onnx; unused by color and oracle
  float score_threshold = 0.5f;  // detections below it are dropped
  std::string config;  // detector config: a file, or inline "k=v;k=v" (detector_config.h); empty:
                       // defaults
};

// Registered names, sorted.
std::vector<std::string> RegisteredDetectors();

// Builds the named detector. Throws std::invalid_argument "unknown detector 'x'; registered:
// color, ffd, onnx, oracle" for an unknown name, and a detector's own error (naming the file) when
// its weights or config cannot be used.
std::unique_ptr<Detector> MakeDetector(const DetectorSpec& spec);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_REGISTRY_H_
