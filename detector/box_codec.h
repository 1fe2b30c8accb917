// FFD's box parameterisation (paper, "Tiled Hungarian Matching", Eq. for b-hat and its inverse):
//   encoded = { (cx - g_x) / g_w, (cy - g_y) / g_h, log(w / W), log(h / H) }
// with (g_x, g_y) the top-left corner of the query's tile, g_w = g_h = tile size, W x H the image.
// The tensor version used by the model's decode lives in model.cc and is checked against this one
// in tests/detector/.
#ifndef FFD_DETECTOR_BOX_CODEC_H_
#define FFD_DETECTOR_BOX_CODEC_H_

#include <array>

#include "common/box.h"
#include "detector/query_layout.h"

namespace ffd::detector {

// cx cy log_w log_h, the order of the model's box output channels.
using EncodedBox = std::array<float, 4>;

// Encodes `box` relative to `tile` of `layout`. Width and height must be positive.
EncodedBox EncodeBox(const BoxF& box, const QueryLayout& layout, int tile);
// The inverse of EncodeBox (the paper's denormalisation).
BoxF DecodeBox(const EncodedBox& encoded, const QueryLayout& layout, int tile);

// Intersection over union; 0 for empty boxes.
float IoU(const BoxF& a, const BoxF& b);  // in float, as the network computes boxes
// True when the boxes share interior area (touching edges do not overlap).
bool Overlaps(const BoxF& a, const BoxF& b);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_BOX_CODEC_H_
