#include "eval/effects/calibration_error.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/rng.h"
#include "scenes/seeds.h"

namespace ffd::eval {

CameraBelief DrawCameraBelief(const CalibrationErrorParams& p, const Eigen::Matrix3d& K,
                              const Eigen::Isometry3d& T_body_camera, std::uint64_t seed) {
  const double sigmas[] = {p.focal_rel_sigma, p.principal_px_sigma, p.mount_angle_sigma,
                           p.mount_offset_sigma};
  for (double s : sigmas)
    if (!(s >= 0) || !std::isfinite(s))
      throw std::invalid_argument("calibration error: every sigma must be finite and >= 0, got " +
                                  std::to_string(s));
  CameraBelief b{K, T_body_camera};
  if (p.ideal) return b;
  scenes::Rng rng(scenes::DeriveSeed(seed, "calibration"));
  const double focal = 1 + p.focal_rel_sigma * rng.Normal();
  b.K(0, 0) *= focal;
  b.K(1, 1) *= focal;
  b.K(0, 2) += p.principal_px_sigma * rng.Normal();
  b.K(1, 2) += p.principal_px_sigma * rng.Normal();
  Eigen::Vector3d angle, offset;
  for (int k = 0; k < 3; ++k) angle[k] = p.mount_angle_sigma * rng.Normal();
  for (int k = 0; k < 3; ++k) offset[k] = p.mount_offset_sigma * rng.Normal();
  const double a = angle.norm();
  const Eigen::Matrix3d R =
      a > 0 ? Eigen::AngleAxisd(a, angle / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
  b.T_body_camera.linear() = T_body_camera.linear() * R;
  b.T_body_camera.translation() += offset;
  return b;
}

}  // namespace ffd::eval
