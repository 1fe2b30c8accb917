// Wind as a force on the vehicle: a seeded gust process. The wind velocity is a mean wind plus
// Ornstein-Uhlenbeck turbulence (per horizontal axis) plus discrete "1 - cos" gusts arriving as a
// Poisson process; the force is quadratic drag, F = 1/2 rho CdA |w| w. The process is stepped on
// a fixed 10 ms grid and interpolated, so the force at a time does not depend on how often or how
// finely it is queried. Deterministic for a seed (scenes::Rng).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "scenes/rng.h"

namespace ffd::eval {

struct WindParams {
  double mean_speed = 0;         // m/s, steady wind
  double direction_deg = 0;      // deg, where the wind blows towards, counter-clockwise from +x
  double turbulence = 0;         // m/s, standard deviation of the turbulence per horizontal axis
  double turbulence_time = 2.0;  // s, correlation time of the turbulence
  double gust_rate = 0;          // 1/s, mean arrivals of discrete gusts
  double gust_speed = 3.0;       // m/s, peak speed of a gust (direction uniform in the plane)
  double gust_duration = 1.5;    // s, length of one gust
  double drag_area = 0.06;       // m^2, Cd * A of the vehicle (about 0.3 m x 0.2 m at Cd 1)
  double air_density = 1.225;    // kg/m^3
};

class WindProcess {
 public:
  WindProcess(const WindParams& params, uint64_t seed);

  // Wind velocity (m/s, world, z = 0) and drag force (N, world) at `t` (s, >= 0, any order).
  std::array<double, 3> Velocity(double t);
  std::array<double, 3> Force(double t);

  static constexpr double kStep = 0.01;  // s, grid of the turbulence

 private:
  void ExtendTo(double t);
  struct Gust {
    double start, dir_x, dir_y;
  };
  WindParams params_;
  scenes::Rng turbulence_rng_, gust_rng_;
  std::vector<std::array<double, 2>> turbulence_;  // m/s at k * kStep
  std::vector<Gust> gusts_;                        // in start order
  double next_gust_ = 0;                           // s, start of the next gust not drawn yet
};

}  // namespace ffd::eval
