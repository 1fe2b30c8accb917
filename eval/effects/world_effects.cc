#include "eval/effects/world_effects.h"

#include <algorithm>
#include <cmath>

#include "common/config_error.h"

namespace ffd::eval {

const std::array<const char*, 5>& FruitColorChoices() {
  static const std::array<const char*, 5> kChoices = {"scene", "mixed", "red", "yellow", "green"};
  return kChoices;
}

std::array<double, 3> ColorTemperatureToRgb(double kelvin) {
  const double t = std::clamp(kelvin, 1000.0, 40000.0) / 100.0;
  double r, g, b;  // 0..255 in the fit
  if (t <= 66) {
    r = 255;
    g = 99.4708025861 * std::log(t) - 161.1195681661;
  } else {
    r = 329.698727446 * std::pow(t - 60, -0.1332047592);
    g = 288.1221695283 * std::pow(t - 60, -0.0755148492);
  }
  if (t >= 66) {
    b = 255;
  } else if (t <= 19) {
    b = 0;
  } else {
    b = 138.5177312231 * std::log(t - 10) - 305.0447927307;
  }
  std::array<double, 3> rgb = {r, g, b};
  double peak = 0;
  for (double& c : rgb) {
    c = std::clamp(c, 0.0, 255.0) / 255.0;
    peak = std::max(peak, c);
  }
  for (double& c : rgb) c /= peak;
  return rgb;
}

void ApplyWorldEffects(const WorldEffects& e, scenes::SceneSpec* spec, const std::string& name) {
  scenes::LightingSpec& light = spec->lighting;
  if (e.light_scale) {
    light.sun_intensity *= *e.light_scale;
    spec->farm.white_light *= *e.light_scale;
    spec->farm.pink_light *= *e.light_scale;
  }
  if (e.color_temperature_k) light.sun_color = ColorTemperatureToRgb(*e.color_temperature_k);
  if (e.sun_elevation_deg) light.sun_elevation_deg = *e.sun_elevation_deg;
  if (e.sun_azimuth_deg) light.sun_azimuth_deg = *e.sun_azimuth_deg;
  scenes::FruitSpec& fruit = spec->fruit;
  if (e.fruit_size_scale) {
    const double s = *e.fruit_size_scale;
    fruit.radius_mean *= s;
    fruit.radius_std *= s;
    fruit.radius_min *= s;
    fruit.radius_max *= s;
  }
  const std::array<double, 3> weights = e.fruit_color == "red"      ? std::array{1.0, 0.0, 0.0}
                                        : e.fruit_color == "yellow" ? std::array{0.0, 1.0, 0.0}
                                        : e.fruit_color == "green"  ? std::array{0.0, 0.0, 1.0}
                                                                    : std::array{1.0, 1.0, 1.0};
  if (e.fruit_color != "scene") {
    fruit.red_weight = weights[0];
    fruit.yellow_weight = weights[1];
    fruit.green_weight = weights[2];
  }
  if (e.leaf_density) {
    spec->orchard.leaf_density = *e.leaf_density;
    spec->farm.leaf_density = *e.leaf_density;
  }
  if (e.distractor_scale) {
    auto scale = [&](int n) { return static_cast<int>(std::lround(n * *e.distractor_scale)); };
    scenes::DistractorSpec& d = spec->distractors;
    d.fallen_fruit_per_plant = scale(d.fallen_fruit_per_plant);
    d.flowers_per_plant = scale(d.flowers_per_plant);
    d.spots_per_plant = scale(d.spots_per_plant);
  }
  try {
    scenes::ValidateSceneSpec(*spec, name);
  } catch (const scenes::SpecError& error) {
    throw ConfigError(std::string(error.what()) + " (after the scenario's world effects)");
  }
}

}  // namespace ffd::eval
