// One rendered camera frame and the camera that took it, in the conventions every module shares
// (ARCHITECTURE.md): row 0 at the top, OpenCV camera axes (x right, y down, z forward), SI units.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace ffd::sim {

// Pinhole intrinsics. Pixel (u, v) covers [u, u+1) x [v, v+1); a camera-frame point p projects to
// u = fx * p.x / p.z + cx, v = fy * p.y / p.z + cy.
struct Intrinsics {
  int width = 0, height = 0;  // px
  double fx = 0, fy = 0;      // px
  double cx = 0, cy = 0;      // px
  Eigen::Matrix3d K() const;
  // Projects a point in camera coordinates to continuous pixel coordinates.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
  // Intrinsics of a MuJoCo camera with vertical field of view `fovy_deg` (square pixels).
  static Intrinsics FromFovy(double fovy_deg, int width, int height);
};

enum Channel : unsigned {
  kRgb = 1u << 0,
  kDepth = 1u << 1,
  kSegmentation = 1u << 2,
};

struct Frame {
  double time = 0;  // s, simulation time
  Intrinsics intrinsics;
  Eigen::Isometry3d T_world_camera =
      Eigen::Isometry3d::Identity();  // camera (OpenCV axes) to world
  std::vector<std::uint8_t> rgb;      // H x W x 3, row-major, row 0 at the top (empty if not asked)
  std::vector<float> depth;  // H x W, metres along the optical axis; 0 where nothing was hit
  std::vector<std::int32_t> geom_id;  // H x W, MuJoCo geom id per pixel; -1 for background / decor
  std::vector<std::int32_t> body_id;  // H x W, body owning that geom; -1 for background / decor

  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
};

}  // namespace ffd::sim
