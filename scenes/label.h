// Ground truth per frame (ARCHITECTURE.md: scenes::Label): for each fruit in view, its visible
// pixels in the segmentation render, the box as their extent, the visible fraction, distance and
// whether it hangs or lies on the ground. Boxes follow the module convention: x0 y0 x1 y1 in pixel
// edges, so one pixel at (u, v) has the box u, v, u + 1, v + 1.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "common/box.h"
#include "scenes/scene_info.h"
#include "sim/frame.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::scenes {

struct LabelOptions {
  int min_visible_pixels = 10;  // fewer visible pixels: the fruit is marked ignore (not dropped)
  bool keep_pixels = true;      // fill FruitLabel::pixels (instance masks)
};

struct FruitLabel {
  int fruit = -1;          // index into SceneInfo::fruit
  int geom_id = -1;        // its MuJoCo geom id (the segmentation value)
  int visible_pixels = 0;  // pixels of the segmentation render showing this fruit
  // Pixels the fruit would cover with nothing in front of it, inside the image: pixel centres whose
  // ray meets the fruit sphere (radius scaled to the area of MuJoCo's tessellated sphere).
  int unoccluded_pixels = 0;
  double visible_fraction = 0;  // visible / unoccluded, clamped to [0, 1]
  Box box;                      // px, extent of the visible pixels (common/box.h)
  double distance = 0;          // m, camera centre to fruit centre
  double depth = 0;             // m, fruit centre along the optical axis
  bool on_ground = false;       // lying on the ground (fallen), not hanging
  bool truncated = false;       // the unoccluded fruit reaches past the image border
  bool ignore = false;          // visible_pixels < min_visible_pixels
  std::vector<int> pixels;      // row-major pixel indices v * width + u of the visible pixels
};

struct GroundTruth {
  int width = 0, height = 0;
  // Every fruit whose unoccluded projection meets the image (fully hidden ones have
  // visible_pixels == 0 and ignore set), in SceneInfo order.
  std::vector<FruitLabel> fruit;
  int CountUsable() const;  // labels with ignore == false
};

// Binds a SceneInfo to a compiled model once (fruit geom ids), then labels frames of its states.
class Labeler {
 public:
  Labeler(const sim::WorldModel& model, const SceneInfo& info, LabelOptions options = {});
  // `frame` must hold a segmentation render (kSegmentation) of `state`.
  GroundTruth Label(const sim::Frame& frame, const sim::WorldState& state) const;
  const std::vector<int>& fruit_geoms() const { return fruit_geoms_; }

 private:
  const SceneInfo& info_;
  LabelOptions options_;
  std::vector<int> fruit_geoms_;    // per fruit
  std::vector<int> geom_to_fruit_;  // per geom, -1 if not a fruit
  double silhouette_scale_ = 1;     // tessellated sphere silhouette radius / radius
};

// One-shot form of Labeler::Label.
GroundTruth Label(const sim::Frame& frame, const SceneInfo& info, const sim::WorldState& state,
                  const LabelOptions& options = {});

}  // namespace ffd::scenes
