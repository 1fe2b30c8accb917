// One detection: a pixel box and its score. Torch-free, shared by the FFD core (DecodeDetections)
// and the Detector interface (detector.h), so the two never need converting.
#ifndef FFD_DETECTOR_DETECTION_H_
#define FFD_DETECTOR_DETECTION_H_

#include "detector/box_codec.h"

namespace ffd::detector {

struct Detection {
  Box box;          // px, continuous, x0 y0 x1 y1, row 0 at the top of the image
  float score = 0;  // confidence in [0, 1] (FFD: fruit probability)
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_DETECTION_H_
