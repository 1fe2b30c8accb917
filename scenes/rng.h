// A deterministic random generator for scene generation: std::mt19937_64 (its output sequence is
// fixed by the C++ standard) with uniform and normal variates computed here from its raw bits, so
// the same seed gives the same scene with every standard library (std::*_distribution may differ).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace ffd::scenes {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t Bits() { return engine_(); }
  // Uniform in [0, 1), 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Uniform integer in [lo, hi] (inclusive), by rejection (no modulo bias).
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    if (span == 0) return static_cast<std::int64_t>(engine_());
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t x;
    do x = engine_();
    while (x >= limit);
    return lo + static_cast<std::int64_t>(x % span);
  }
  // Standard normal by Box-Muller (one variate per call, no cached state).
  double Normal() {
    const double u1 = 1.0 - Uniform01();  // (0, 1]
    const double u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  // Normal truncated to [lo, hi] by rejection (falls back to clamping after 64 tries).
  double TruncatedNormal(double mean, double stddev, double lo, double hi) {
    for (int i = 0; i < 64; ++i) {
      const double x = Normal(mean, stddev);
      if (x >= lo && x <= hi) return x;
    }
    return std::fmin(hi, std::fmax(lo, mean));
  }
  bool Bernoulli(double p) { return Uniform01() < p; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace ffd::scenes
