#include "controller/target_localisation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ffd::controller {

const char* LocalisationStatusName(LocalisationStatus status) {
  switch (status) {
    case LocalisationStatus::kOk:
      return "ok";
    case LocalisationStatus::kOutsideImage:
      return "outside_image";
    case LocalisationStatus::kNoDepth:
      return "no_depth";
    case LocalisationStatus::kPartial:
      return "partial";
    case LocalisationStatus::kSizeMismatch:
      return "size_mismatch";
    case LocalisationStatus::kMixedDepth:
      return "mixed_depth";
  }
  return "unknown";
}

std::vector<float> ValidDepths(const CameraView& camera, int u0, int v0, int u1, int v1,
                               double min_depth, double max_depth) {
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, camera.width);
  v1 = std::min(v1, camera.height);
  std::vector<float> values;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const float d = camera.depth[static_cast<size_t>(v) * camera.width + u];
      if (d >= min_depth && d <= max_depth) values.push_back(d);
    }
  }
  return values;
}

double MedianDepth(const CameraView& camera, int u0, int v0, int u1, int v1, double min_depth,
                   double max_depth, int min_valid, int* count) {
  std::vector<float> values = ValidDepths(camera, u0, v0, u1, v1, min_depth, max_depth);
  if (count) *count = static_cast<int>(values.size());
  if (values.empty() || static_cast<int>(values.size()) < min_valid) return 0;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

namespace {
// The ray through the box centre in the camera frame, with z = 1.
Eigen::Vector3d CentreRay(const Detection& detection, const CameraView& camera) {
  return camera.K.inverse() * Eigen::Vector3d(0.5 * (detection.box.x0 + detection.box.x1),
                                              0.5 * (detection.box.y0 + detection.box.y1), 1);
}

// The median of the farthest layer of `sorted` (ascending) depths: the window of width
// max_depth_spread holding the most readings among those that start within a window's width of
// the farthest start still holding min_layer_fraction of them; 0 when no window does, or when
// more than noise lies beyond it.
double FarthestLayerDepth(const std::vector<float>& sorted, const LocalisationParams& params) {
  if (!(params.min_layer_fraction > 0) || params.min_layer_fraction > 1) return 0;
  const size_t n = sorted.size();
  const size_t need = std::max<size_t>(
      std::max(params.min_valid_pixels, 1),
      static_cast<size_t>(std::ceil(params.min_layer_fraction * static_cast<double>(n))));
  std::vector<size_t> end(n);  // end[i]: one past the last reading within the window from i
  for (size_t i = 0, j = 0; i < n; ++i) {
    j = std::max(j, i);
    while (j < n && sorted[j] <= sorted[i] + params.max_depth_spread) ++j;
    end[i] = j;
  }
  size_t farthest = n;
  for (size_t i = n; i-- > 0;) {
    if (end[i] - i >= need) {
      farthest = i;
      break;
    }
  }
  if (farthest == n) return 0;
  size_t best = farthest;
  for (size_t i = farthest; i-- > 0 && sorted[i] >= sorted[farthest] - params.max_depth_spread;) {
    if (end[i] - i > end[best] - best) best = i;
  }
  // More readings beyond it than noise gives: a farther surface too small to trust (the fruit
  // mostly hidden), and the layer found is what hides it.
  constexpr double kFarNoiseShare = 0.1;
  if (static_cast<double>(n - end[best]) > kFarNoiseShare * static_cast<double>(n)) return 0;
  return sorted[best + (end[best] - best) / 2];
}

// Whether the strip [u0, u1) x [v0, v1) just past a box edge says that edge cuts the fruit: it
// lies wholly outside the image, or its valid depths' median is nearer than `surface` by the
// occlusion margin (no valid depth there says nothing: not cut).
bool EdgeCut(const CameraView& camera, int u0, int v0, int u1, int v1, double surface,
             const LocalisationParams& params) {
  if (u1 <= 0 || v1 <= 0 || u0 >= camera.width || v0 >= camera.height) return true;
  std::vector<float> d = ValidDepths(camera, u0, v0, u1, v1, params.min_depth, params.max_depth);
  if (d.empty()) return false;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2] < surface - params.occlusion_margin;
}

// The image point of the centre of the round fruit whose visible part `box` bounds, its surface
// at depth `surface` (LocalisationParams::recentre_cut_boxes).
Eigen::Vector2d FruitCentreInImage(const Box& box, const CameraView& camera, double surface,
                                   const LocalisationParams& params) {
  Eigen::Vector2d c(0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1));
  if (!params.recentre_cut_boxes) return c;
  const double w = box.x1 - box.x0, h = box.y1 - box.y0, diameter = std::max(w, h);
  constexpr int kStrip = 2;  // px looked at past each edge
  const int x0 = static_cast<int>(std::floor(box.x0)), x1 = static_cast<int>(std::ceil(box.x1));
  const int y0 = static_cast<int>(std::floor(box.y0)), y1 = static_cast<int>(std::ceil(box.y1));
  if (w < diameter) {
    const bool left = EdgeCut(camera, x0 - kStrip, y0, x0, y1, surface, params);
    const bool right = EdgeCut(camera, x1, y0, x1 + kStrip, y1, surface, params);
    if (left != right) c.x() = left ? box.x1 - 0.5 * diameter : box.x0 + 0.5 * diameter;
  }
  if (h < diameter) {
    const bool top = EdgeCut(camera, x0, y0 - kStrip, x1, y0, surface, params);
    const bool bottom = EdgeCut(camera, x0, y1, x1, y1 + kStrip, surface, params);
    if (top != bottom) c.y() = top ? box.y1 - 0.5 * diameter : box.y0 + 0.5 * diameter;
  }
  return c;
}

Eigen::Isometry3d WorldFromCamera(const CameraView& camera, const RigidState& odometry) {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.linear() = odometry.orientation.toRotationMatrix();
  T_world_body.translation() = odometry.position;
  return T_world_body * camera.T_body_camera;
}
}  // namespace

LocalisedTarget LocaliseDetection(const Detection& detection, const CameraView& camera,
                                  const RigidState& odometry, const LocalisationParams& params) {
  LocalisedTarget out;
  out.score = detection.score;
  const double cu = 0.5 * (detection.box.x0 + detection.box.x1),
               cv = 0.5 * (detection.box.y0 + detection.box.y1);
  const double hw = 0.5 * params.central_fraction * std::abs(detection.box.x1 - detection.box.x0);
  const double hh = 0.5 * params.central_fraction * std::abs(detection.box.y1 - detection.box.y0);
  // Pixel (u, v) covers [u, u+1): the region's pixels are those whose centres fall inside it.
  const int u0 = static_cast<int>(std::ceil(cu - hw - 0.5)),
            u1 = static_cast<int>(std::floor(cu + hw - 0.5)) + 1;
  const int v0 = static_cast<int>(std::ceil(cv - hh - 0.5)),
            v1 = static_cast<int>(std::floor(cv + hh - 0.5)) + 1;
  if (!camera.valid() || u1 <= 0 || v1 <= 0 || u0 >= camera.width || v0 >= camera.height) {
    out.status = LocalisationStatus::kOutsideImage;
    return out;
  }
  const double w = std::abs(detection.box.x1 - detection.box.x0),
               h = std::abs(detection.box.y1 - detection.box.y0);
  // Boxes cut by the image border are kept (as before): their depth is still the fruit's.
  const bool at_border = std::min(detection.box.x0, detection.box.y0) <= 0.5 ||
                         detection.box.x1 >= camera.width - 0.5 ||
                         detection.box.y1 >= camera.height - 0.5;
  if (!at_border && std::min(w, h) < params.min_box_aspect * std::max(w, h)) {
    out.status = LocalisationStatus::kPartial;
    return out;
  }
  std::vector<float> depths = ValidDepths(camera, u0, v0, std::max(u1, u0 + 1),
                                          std::max(v1, v0 + 1), params.min_depth, params.max_depth);
  if (depths.empty() || static_cast<int>(depths.size()) < params.min_valid_pixels) {
    out.status = LocalisationStatus::kNoDepth;
    return out;
  }
  std::sort(depths.begin(), depths.end());
  const auto quantile = [&](double q) {
    return static_cast<double>(depths[static_cast<size_t>(q * (depths.size() - 1) + 0.5)]);
  };
  out.depth = depths[depths.size() / 2];  // the median, as MedianDepth
  if (quantile(0.9) - quantile(0.1) > params.max_depth_spread) {
    out.depth = FarthestLayerDepth(depths, params);
    if (!(out.depth > 0)) {
      out.status = LocalisationStatus::kMixedDepth;
      return out;
    }
    out.layered = true;
  }
  const double expected = 2 * params.centre_behind_surface * camera.K(0, 0) /
                          (out.depth + params.centre_behind_surface);
  if (std::abs(std::max(w, h) - expected) > params.size_tolerance * expected) {
    out.status = LocalisationStatus::kSizeMismatch;
    return out;
  }
  // Depth is along the optical axis: the ray's point with z = depth, then on to the centre.
  const Eigen::Vector2d centre = FruitCentreInImage(detection.box, camera, out.depth, params);
  const Eigen::Vector3d ray = camera.K.inverse() * Eigen::Vector3d(centre.x(), centre.y(), 1);
  out.p_camera = out.depth * ray + params.centre_behind_surface * ray.normalized();
  out.p_world = WorldFromCamera(camera, odometry) * out.p_camera;
  out.status = LocalisationStatus::kOk;
  return out;
}

double SizeRange(const Detection& detection, const CameraView& camera,
                 const LocalisationParams& params) {
  const double size = std::max(std::abs(detection.box.x1 - detection.box.x0),
                               std::abs(detection.box.y1 - detection.box.y0));
  if (size <= 0) return 0;
  // LocaliseDetection's expected size inverted: size = 2 r fx / (surface depth + r), and the
  // centre lies at depth (surface + r) on the ray.
  const double z = 2 * params.centre_behind_surface * camera.K(0, 0) / size;
  const Eigen::Vector3d ray = CentreRay(detection, camera);
  return z * ray.norm();
}

bool ShouldSee(const Eigen::Vector3d& p_world, const CameraView& camera, const RigidState& odometry,
               const LocalisationParams& params) {
  if (!camera.valid()) return false;
  const Eigen::Vector3d p = WorldFromCamera(camera, odometry).inverse() * p_world;
  const double surface = p.z() - params.centre_behind_surface;
  if (surface < params.min_depth || surface > params.max_depth) return false;
  const double u = camera.K(0, 0) * p.x() / p.z() + camera.K(0, 2);
  const double v = camera.K(1, 1) * p.y() / p.z() + camera.K(1, 2);
  const double radius = camera.K(0, 0) * params.centre_behind_surface / p.z();
  if (u < radius || v < radius || u > camera.width - radius || v > camera.height - radius)
    return false;
  // The 3x3 pixels at the centre: a valid median well in front of the fruit's surface hides it.
  const int cu = static_cast<int>(u), cv = static_cast<int>(v);
  std::vector<float> depths =
      ValidDepths(camera, cu - 1, cv - 1, cu + 2, cv + 2, params.min_depth, params.max_depth);
  if (depths.empty()) return true;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return depths[depths.size() / 2] >= surface - params.occlusion_margin;
}

void BoxRay(const Detection& detection, const CameraView& camera, const RigidState& odometry,
            Eigen::Vector3d* origin, Eigen::Vector3d* direction) {
  const Eigen::Isometry3d T_world_camera = WorldFromCamera(camera, odometry);
  const Eigen::Vector3d ray = CentreRay(detection, camera);
  *origin = T_world_camera.translation();
  *direction = (T_world_camera.linear() * ray).normalized();
}

std::vector<bool> DuplicateBoxes(const std::vector<Detection>& detections, double iou) {
  std::vector<bool> duplicate(detections.size(), false);
  if (!(iou > 0)) return duplicate;
  std::vector<size_t> order(detections.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return detections[a].score > detections[b].score; });
  auto overlap = [](const Box& a, const Box& b) {
    const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
    const double h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
    if (w <= 0 || h <= 0) return 0.0;
    const double both = w * h;
    return both / (a.Area() + b.Area() - both);
  };
  std::vector<size_t> kept;
  for (const size_t k : order) {
    for (const size_t j : kept) {
      if (overlap(detections[k].box, detections[j].box) >= iou) {
        duplicate[k] = true;
        break;
      }
    }
    if (!duplicate[k]) kept.push_back(k);
  }
  return duplicate;
}

}  // namespace ffd::controller
