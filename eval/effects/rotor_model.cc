#include "eval/effects/rotor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/rng.h"
#include "scenes/seeds.h"

namespace ffd::eval {

RotorModel::RotorModel(const RotorModelParams& p, std::uint64_t seed) : params_(p) {
  auto positive = [](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("rotor model: ") + key + " must be > 0, got " +
                                  std::to_string(v));
  };
  positive(p.cell_full, "cell_full");
  positive(p.cell_empty, "cell_empty");
  positive(p.capacity_ah, "capacity_ah");
  positive(p.specific_thrust, "specific_thrust");
  if (!(p.cell_empty < p.cell_full))
    throw std::invalid_argument("rotor model: cell_empty must be below cell_full");
  if (p.cells < 1 || p.cells > 24) throw std::invalid_argument("rotor model: cells must be 1..24");
  if (!(p.thrust_spread >= 0 && p.thrust_spread < 0.3))
    throw std::invalid_argument("rotor model: thrust_spread must be in [0, 0.3)");
  if (!(p.internal_resistance >= 0 && std::isfinite(p.internal_resistance)))
    throw std::invalid_argument("rotor model: internal_resistance must be >= 0");
  if (!(p.start_charge > 0 && p.start_charge <= 1))
    throw std::invalid_argument("rotor model: start_charge must be in (0, 1]");
  scenes::Rng rng(scenes::DeriveSeed(seed, "rotor_spread"));
  for (double& s : spread_) s = 1 + p.thrust_spread * rng.Normal();
  charge_ = p.start_charge;
  voltage_ = OpenCircuit();
}

double RotorModel::OpenCircuit() const {
  return params_.cells * (params_.cell_empty + (params_.cell_full - params_.cell_empty) * charge_);
}

std::array<double, RotorModel::kRotors> RotorModel::Deliver(
    const std::array<double, kRotors>& command, double dt) {
  if (params_.ideal) return command;
  double total = 0;
  for (double c : command) total += std::max(0.0, c);
  const double power = total / params_.specific_thrust;  // W
  const double ocv = OpenCircuit();
  // V = OCV - (P / V) R  =>  V^2 - OCV V + P R = 0, the larger root (the pack's operating point).
  const double disc = ocv * ocv - 4 * power * params_.internal_resistance;
  voltage_ = disc > 0 ? 0.5 * (ocv + std::sqrt(disc)) : 0.5 * ocv;
  if (reference_voltage_ < 0) reference_voltage_ = voltage_;  // the ESCs' calibration point
  const double current = voltage_ > 0 ? power / voltage_ : 0;
  charge_ = std::max(0.0, charge_ - current * dt / 3600 / params_.capacity_ah);
  const double sag = (voltage_ / reference_voltage_) * (voltage_ / reference_voltage_);
  std::array<double, kRotors> out{};
  for (int i = 0; i < kRotors; ++i) out[i] = command[i] * spread_[i] * sag;
  return out;
}

}  // namespace ffd::eval
