// What the rotors deliver of the thrust the controller commands: each rotor has its own
// efficiency (motors and propellers differ by a few percent), and all of them lose thrust as the
// battery sags, since the ESCs turn a throttle into a voltage, not into newtons. Seeded.
//
//   thrust_i = command_i * spread_i * (V(t) / V(0))^2
//   V(t)     = OCV(state of charge) - I(t) R,   I = P / V,   P = sum(command_i) / specific_thrust
// The state of charge falls by the charge drawn; OCV is linear from full to empty over the pack's
// usable range.
#pragma once

#include <array>
#include <cstdint>

namespace ffd::eval {

// Defaults: a 4S 5 Ah LiPo and a 10-inch propulsion set. Sources:
//   [LIPO] LiPo cells: 4.2 V full, about 3.5 V at the end of the usable range under load;
//          a 5 Ah 4S pack of 25C class has about 20 mOhm internal resistance.
//   [PROP] T-Motor MN-series test data: 8-12 g of thrust per watt near hover (1 N per 10 W).
//   [SPREAD] motor and propeller manufacturing spread: a few percent of thrust at one throttle.
struct RotorModelParams {
  bool ideal = false;           // true: every rotor delivers exactly its command
  double thrust_spread = 0.03;  // relative standard deviation per rotor [SPREAD]
  double cell_full = 4.2;       // V per cell [LIPO]
  double cell_empty = 3.5;      // V per cell at the end of the usable range [LIPO]
  int cells = 4;
  double capacity_ah = 5.0;            // A h
  double internal_resistance = 0.020;  // Ohm, pack [LIPO]
  double start_charge = 0.9;           // state of charge at take-off (0..1)
  double specific_thrust = 0.1;        // N per W of electric power [PROP]
};

class RotorModel {
 public:
  static constexpr int kRotors = 4;
  RotorModel(const RotorModelParams& params, std::uint64_t seed);

  // The thrusts delivered for `command` (N) over the next `dt` s; advances the battery.
  std::array<double, kRotors> Deliver(const std::array<double, kRotors>& command, double dt);

  const std::array<double, kRotors>& spread() const { return spread_; }
  double voltage() const { return voltage_; }  // V, under the last load
  double charge() const { return charge_; }    // state of charge

 private:
  double OpenCircuit() const;

  RotorModelParams params_;
  std::array<double, kRotors> spread_{};
  double charge_ = 1, voltage_ = 0, reference_voltage_ = -1;
};

}  // namespace ffd::eval
