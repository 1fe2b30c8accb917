// The Detector interface: an RGB image in, scored boxes out (no NMS anywhere), plus the
// detector's name and the latency of its last call. Free of LibTorch, OpenCV and MuJoCo, so eval/
// and controller-facing code include it on any machine; detectors are made by name through
// registry.h.
#ifndef FFD_DETECTOR_DETECTOR_H_
#define FFD_DETECTOR_DETECTOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "common/box.h"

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
// How a width x height image is fitted to a network input of another size: scaled by one factor
// to fit inside it (aspect kept), centred, the rest padded with grey kLetterboxGrey (letterbox).
// The scaled size is rounded to whole pixels, so x and y scale by scaled_width / width and
// scaled_height / height exactly, and boxes map back without error.
struct Letterbox {
  int width = 0, height = 0;                // the caller's image, px
  int input_width = 0, input_height = 0;    // the network input, px
  int scaled_width = 0, scaled_height = 0;  // the image inside the input, px
  int offset_x = 0, offset_y = 0;           // its top-left corner in the input, px
  bool identity() const { return width == input_width && height == input_height; }
  double scale_x() const { return static_cast<double>(scaled_width) / width; }
  double scale_y() const { return static_cast<double>(scaled_height) / height; }
};
constexpr uint8_t kLetterboxGrey = 114;  // the padding YOLO-style letterboxes use
Letterbox FitLetterbox(int width, int height, int input_width, int input_height);

// Boxes found on the network input back in pixels of the caller's image, clipped to it.
std::vector<Detection> FromLetterbox(std::vector<Detection> detections, const Letterbox& fit);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_DETECTOR_H_
