// FFD's box parameterisation (paper, "Tiled Hungarian Matching", Eq. for b-hat and its inverse):
//   encoded = { (cx - g_x) / g_w, (cy - g_y) / g_h, log(w / W), log(h / H) }
// with (g_x, g_y) the top-left corner of the query's tile, g_w = g_h = tile size, W x H the image.
// The tensor version used by the model's decode lives in model.cc and is checked against this one
// in tests/detector/.
#ifndef FFD_DETECTOR_BOX_CODEC_H_
#define FFD_DETECTOR_BOX_CODEC_H_

#include <array>

#include "detector/query_layout.h"

namespace ffd::detector {

// Pixel box, continuous coordinates, x0 < x1, y0 < y1 (ARCHITECTURE.md convention).
struct Box {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float Width() const { return x1 - x0; }
  float Height() const { return y1 - y0; }
  float CenterX() const { return 0.5f * (x0 + x1); }
  float CenterY() const { return 0.5f * (y0 + y1); }
  float Area() const { return Width() * Height(); }
};

// cx cy log_w log_h, the order of the model's box output channels.
using EncodedBox = std::array<float, 4>;

// Encodes `box` relative to `tile` of `layout`. Width and height must be positive.
EncodedBox EncodeBox(const Box& box, const QueryLayout& layout, int tile);
// The inverse of EncodeBox (the paper's denormalisation).
Box DecodeBox(const EncodedBox& encoded, const QueryLayout& layout, int tile);

// Intersection over union; 0 for empty boxes.
float IoU(const Box& a, const Box& b);
// True when the boxes share interior area (touching edges do not overlap).
bool Overlaps(const Box& a, const Box& b);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_BOX_CODEC_H_
