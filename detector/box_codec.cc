#include "detector/box_codec.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ffd::detector {

EncodedBox EncodeBox(const BoxF& box, const QueryLayout& layout, int tile) {
  if (!(box.Width() > 0.f && box.Height() > 0.f)) {
    throw std::invalid_argument(
        "EncodeBox: box must have positive size, got w = " + std::to_string(box.Width()) +
        ", h = " + std::to_string(box.Height()));
  }
  const float g = static_cast<float>(layout.tile_size);
  return {(box.CenterX() - layout.TileOriginX(tile)) / g,
          (box.CenterY() - layout.TileOriginY(tile)) / g,
          std::log(box.Width() / static_cast<float>(layout.image_width)),
          std::log(box.Height() / static_cast<float>(layout.image_height))};
}

BoxF DecodeBox(const EncodedBox& e, const QueryLayout& layout, int tile) {
  const float g = static_cast<float>(layout.tile_size);
  const float cx = e[0] * g + layout.TileOriginX(tile);
  const float cy = e[1] * g + layout.TileOriginY(tile);
  const float w = std::exp(e[2]) * static_cast<float>(layout.image_width);
  const float h = std::exp(e[3]) * static_cast<float>(layout.image_height);
  return {cx - 0.5f * w, cy - 0.5f * h, cx + 0.5f * w, cy + 0.5f * h};
}

float IoU(const BoxF& a, const BoxF& b) {
  const float iw = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const float ih = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (iw <= 0.f || ih <= 0.f) return 0.f;
  const float inter = iw * ih;
  const float uni = a.Area() + b.Area() - inter;
  return uni > 0.f ? inter / uni : 0.f;
}

bool Overlaps(const BoxF& a, const BoxF& b) {
  return std::min(a.x1, b.x1) > std::max(a.x0, b.x0) && std::min(a.y1, b.y1) > std::max(a.y0, b.y0);
}

}  // namespace ffd::detector
