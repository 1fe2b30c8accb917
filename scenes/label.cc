#include "scenes/label.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ffd::scenes {

int GroundTruth::CountUsable() const {
  return static_cast<int>(
      std::count_if(fruit.begin(), fruit.end(), [](const FruitLabel& l) { return !l.ignore; }));
}

Labeler::Labeler(const sim::WorldModel& model, const SceneInfo& info, LabelOptions options)
    : info_(info), options_(options) {
  const mjModel* m = model.mj();
  geom_to_fruit_.assign(m->ngeom, -1);
  for (size_t i = 0; i < info.fruit.size(); ++i) {
    const int g = model.GeomId(info.fruit[i].geom);
    fruit_geoms_.push_back(g);
    geom_to_fruit_[g] = static_cast<int>(i);
  }
  // MuJoCo draws spheres with numslices x numstacks facets; its silhouette is a polygon inscribed
  // in the circle. Use the radius of the circle with the same area as a regular n-gon (n =
  // numslices).
  const int n = std::max(3, m->vis.quality.numslices);
  silhouette_scale_ = std::sqrt(n / (2 * M_PI) * std::sin(2 * M_PI / n));
}

GroundTruth Labeler::Label(const sim::Frame& frame, const sim::WorldState& state) const {
  const int w = frame.width(), h = frame.height();
  if (frame.geom_id.size() != static_cast<size_t>(w) * h) {
    throw std::invalid_argument(
        "scenes::Label needs a frame with a segmentation render (kSegmentation), got " +
        std::to_string(frame.geom_id.size()) + " ids for " + std::to_string(w) + "x" +
        std::to_string(h));
  }
  GroundTruth gt;
  gt.width = w;
  gt.height = h;
  const mjData* d = state.mj_data();
  const sim::Intrinsics& K = frame.intrinsics;
  const Eigen::Isometry3d T_camera_world = frame.T_world_camera.inverse();
  const Eigen::Vector3d camera_pos = frame.T_world_camera.translation();

  // Visible pixels per fruit from the segmentation.
  std::vector<std::vector<int>> pixels(info_.fruit.size());
  for (int i = 0; i < w * h; ++i) {
    const int g = frame.geom_id[i];
    if (g < 0 || g >= static_cast<int>(geom_to_fruit_.size())) continue;
    const int f = geom_to_fruit_[g];
    if (f >= 0) pixels[f].push_back(i);
  }

  for (size_t f = 0; f < info_.fruit.size(); ++f) {
    const int g = fruit_geoms_[f];
    const Eigen::Vector3d center_w(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1],
                                   d->geom_xpos[3 * g + 2]);
    const Eigen::Vector3d c = T_camera_world * center_w;  // camera frame (OpenCV axes)
    const double r = info_.fruit[f].radius * silhouette_scale_;
    FruitLabel label;
    label.fruit = static_cast<int>(f);
    label.geom_id = g;
    label.distance = (center_w - camera_pos).norm();
    label.depth = c.z();
    label.on_ground = info_.fruit[f].on_ground;
    // Unoccluded coverage: pixel centres whose ray meets the sphere, within a bounding window.
    if (c.z() > r) {
      const double du = K.fx * r / (c.z() - r) + 2, dv = K.fy * r / (c.z() - r) + 2;
      const Eigen::Vector2d p = K.Project(c);
      const int u0 = static_cast<int>(std::floor(p.x() - du)),
                u1 = static_cast<int>(std::ceil(p.x() + du));
      const int v0 = static_cast<int>(std::floor(p.y() - dv)),
                v1 = static_cast<int>(std::ceil(p.y() + dv));
      label.truncated = u0 < 0 || v0 < 0 || u1 > w || v1 > h;
      const double c2 = c.squaredNorm(), r2 = r * r;
      for (int v = std::max(0, v0); v < std::min(h, v1); ++v) {
        for (int u = std::max(0, u0); u < std::min(w, u1); ++u) {
          const Eigen::Vector3d ray((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1.0);
          const double t = c.dot(ray) / ray.squaredNorm();  // closest approach along the ray
          if (t > 0 && c2 - t * t * ray.squaredNorm() <= r2) ++label.unoccluded_pixels;
        }
      }
    }
    label.visible_pixels = static_cast<int>(pixels[f].size());
    if (label.unoccluded_pixels == 0 && label.visible_pixels == 0) continue;  // not in view
    label.visible_fraction =
        label.unoccluded_pixels > 0
            ? std::min(1.0, static_cast<double>(label.visible_pixels) / label.unoccluded_pixels)
            : (label.visible_pixels > 0 ? 1.0 : 0.0);
    if (label.visible_pixels > 0) {
      int x0 = w, y0 = h, x1 = -1, y1 = -1;
      for (const int i : pixels[f]) {
        const int u = i % w, v = i / w;
        x0 = std::min(x0, u);
        x1 = std::max(x1, u);
        y0 = std::min(y0, v);
        y1 = std::max(y1, v);
      }
      label.box = {static_cast<double>(x0), static_cast<double>(y0), x1 + 1.0, y1 + 1.0};
    }
    label.ignore = label.visible_pixels < options_.min_visible_pixels;
    if (options_.keep_pixels) label.pixels = std::move(pixels[f]);
    gt.fruit.push_back(std::move(label));
  }
  return gt;
}

GroundTruth Label(const sim::Frame& frame, const SceneInfo& info, const sim::WorldState& state,
                  const LabelOptions& options) {
  return Labeler(state.model(), info, options).Label(frame, state);
}

}  // namespace ffd::scenes
