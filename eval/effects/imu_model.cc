#include "eval/effects/imu_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/seeds.h"

namespace ffd::eval {

ImuErrorModel::ImuErrorModel(const ImuErrorParams& params, std::uint64_t seed)
    : params_(params), rng_(scenes::DeriveSeed(seed, "imu")) {
  const double values[] = {
      params.gyro_noise_density,  params.gyro_bias_sigma,  params.gyro_bias_walk,
      params.accel_noise_density, params.accel_bias_sigma, params.accel_bias_walk,
      params.vibration_accel,     params.vibration_gyro,   params.vibration_hz};
  for (double v : values)
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument(
          "imu: every noise, bias and vibration figure must be finite and >= 0, got " +
          std::to_string(v));
  gyro_bias_ = Gauss3(params.gyro_bias_sigma);
  accel_bias_ = Gauss3(params.accel_bias_sigma);
  for (int k = 0; k < 3; ++k) {
    phase_accel_[k] = rng_.Uniform(0, 2 * M_PI);
    phase_gyro_[k] = rng_.Uniform(0, 2 * M_PI);
  }
}

Eigen::Vector3d ImuErrorModel::Gauss3(double sigma) {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = sigma * rng_.Normal();  // always draw: fixed sequence
  return v;
}

ImuReading ImuErrorModel::Apply(double t, const ImuReading& truth, double nominal_dt) {
  if (params_.ideal) return truth;
  if (last_t_ >= 0 && !(t > last_t_))
    throw std::invalid_argument("imu: sample times must increase (" + std::to_string(t) +
                                " after " + std::to_string(last_t_) + ")");
  const double dt = last_t_ < 0 ? nominal_dt : t - last_t_;
  last_t_ = t;
  gyro_bias_ += Gauss3(params_.gyro_bias_walk * std::sqrt(dt));
  accel_bias_ += Gauss3(params_.accel_bias_walk * std::sqrt(dt));
  const double w = 2 * M_PI * params_.vibration_hz * t;
  ImuReading out;
  out.gyro = truth.gyro + gyro_bias_ + Gauss3(params_.gyro_noise_density / std::sqrt(dt));
  out.accel = truth.accel + accel_bias_ + Gauss3(params_.accel_noise_density / std::sqrt(dt));
  for (int k = 0; k < 3; ++k) {
    out.gyro[k] += params_.vibration_gyro * std::sin(w + phase_gyro_[k]);
    out.accel[k] += params_.vibration_accel * std::sin(w + phase_accel_[k]);
  }
  return out;
}

}  // namespace ffd::eval
