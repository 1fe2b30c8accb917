// The Detector interface: an RGB image in, scored boxes out (no NMS anywhere), plus the
// detector's name and the latency of its last call. Free of LibTorch, OpenCV and MuJoCo, so eval/
// and controller-facing code include it on any machine; detectors are made by name through
// registry.h.
#ifndef FFD_DETECTOR_DETECTOR_H_
#define FFD_DETECTOR_DETECTOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "detector/detection.h"

namespace ffd::detector {

// A non-owning view of an RGB image: height x width x 3 uint8, row-major, row 0 at the top
// (ARCHITECTURE.md), rows `stride` bytes apart (0: tightly packed, width * 3).
struct Image {
  const uint8_t* rgb = nullptr;
  int width = 0;   // px
  int height = 0;  // px
  int stride = 0;  // bytes per row; 0 means width * 3

  int RowBytes() const { return stride > 0 ? stride : width * 3; }
  const uint8_t* Row(int y) const { return rgb + static_cast<size_t>(y) * RowBytes(); }
};

// Throws std::invalid_argument naming `who` and the values when `image` has no pixels, a
// non-positive size or a stride below width * 3.
void ValidateImage(const Image& image, const std::string& who);

class Detector {
 public:
  virtual ~Detector();

  // Registry name ("color", "ffd", "oracle", ...).
  virtual std::string name() const = 0;
  // True for detectors that read ground truth (the oracle): every result that reports this
  // detector must label it as such (ARCHITECTURE.md: ground truth flows only into eval/ and the
  // explicitly named oracle).
  virtual bool uses_ground_truth() const { return false; }

  // Validates `image`, runs the detector and records the wall-clock latency of the call.
  // Boxes in pixels of `image`, inside it (the oracle returns its ground truth as given);
  // scores in [0, 1]; no NMS.
  std::vector<Detection> Detect(const Image& image);

  // Wall-clock time of the last Detect call (validation and DetectImpl), ms; 0 before any call.
  double last_latency_ms() const { return last_latency_ms_; }

 protected:
  // The detector itself; `image` is already validated.
  virtual std::vector<Detection> DetectImpl(const Image& image) = 0;

 private:
  double last_latency_ms_ = 0;
};

// Clips every box to [0, width] x [0, height] and drops boxes left without area.
std::vector<Detection> ClipToImage(std::vector<Detection> detections, int width, int height);
// Boxes found on a network input of input_width x input_height back in pixels of the caller's
// width x height image (scaled when the sizes differ), clipped to it.
std::vector<Detection> ToImagePixels(std::vector<Detection> detections, int input_width,
                                     int input_height, int width, int height);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_DETECTOR_H_
