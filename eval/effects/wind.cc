#include "eval/effects/wind.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/seeds.h"

namespace ffd::eval {

WindProcess::WindProcess(const WindParams& params, uint64_t seed)
    : params_(params),
      turbulence_rng_(scenes::DeriveSeed(seed, "wind_turbulence")),
      gust_rng_(scenes::DeriveSeed(seed, "wind_gusts")) {
  // Start in the stationary distribution, so the first seconds are as gusty as the rest.
  turbulence_.push_back({turbulence_rng_.Normal(0, params_.turbulence),
                         turbulence_rng_.Normal(0, params_.turbulence)});
  if (params_.gust_rate > 0)
    next_gust_ = -std::log(1.0 - gust_rng_.Uniform01()) / params_.gust_rate;
}

void WindProcess::ExtendTo(double t) {
  // Exact OU discretisation: x' = a x + sigma sqrt(1 - a^2) n, a = exp(-dt / tau).
  const double a = std::exp(-kStep / params_.turbulence_time);
  const double b = params_.turbulence * std::sqrt(1 - a * a);
  while ((turbulence_.size() - 1) * kStep < t + kStep) {
    const auto& last = turbulence_.back();
    turbulence_.push_back(
        {a * last[0] + b * turbulence_rng_.Normal(), a * last[1] + b * turbulence_rng_.Normal()});
  }
  while (params_.gust_rate > 0 && next_gust_ <= t) {
    const double heading = gust_rng_.Uniform(0, 2 * M_PI);
    gusts_.push_back({next_gust_, std::cos(heading), std::sin(heading)});
    next_gust_ += -std::log(1.0 - gust_rng_.Uniform01()) / params_.gust_rate;
  }
}

std::array<double, 3> WindProcess::Velocity(double t) {
  if (!(t >= 0)) throw std::invalid_argument("wind: time must be >= 0, got " + std::to_string(t));
  ExtendTo(t);
  const double dir = params_.direction_deg * M_PI / 180;
  double wx = params_.mean_speed * std::cos(dir), wy = params_.mean_speed * std::sin(dir);
  const size_t k = static_cast<size_t>(t / kStep);
  if (k + 1 >= turbulence_.size()) ExtendTo(t + kStep);  // guards rounding of t / kStep
  const double f = t / kStep - k;
  wx += (1 - f) * turbulence_[k][0] + f * turbulence_[k + 1][0];
  wy += (1 - f) * turbulence_[k][1] + f * turbulence_[k + 1][1];
  // Only gusts that started within one duration before t can blow now (gusts_ is in start order).
  auto first = std::lower_bound(gusts_.begin(), gusts_.end(), t - params_.gust_duration,
                                [](const Gust& g, double start) { return g.start < start; });
  for (auto it = first; it != gusts_.end() && it->start <= t; ++it) {
    const Gust& g = *it;
    const double s = (t - g.start) / params_.gust_duration;
    if (s < 0 || s > 1) continue;
    const double speed = 0.5 * params_.gust_speed * (1 - std::cos(2 * M_PI * s));
    wx += speed * g.dir_x;
    wy += speed * g.dir_y;
  }
  return {wx, wy, 0};
}

std::array<double, 3> WindProcess::Force(double t) {
  const auto w = Velocity(t);
  const double speed = std::hypot(w[0], w[1]);
  const double k = 0.5 * params_.air_density * params_.drag_area * speed;  // N / (m/s)
  return {k * w[0], k * w[1], 0};
}

}  // namespace ffd::eval
