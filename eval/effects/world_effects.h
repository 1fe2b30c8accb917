// World effects of a scenario (the conditions sweeps vary): light, fruit, leaves and distractors,
// applied as edits of the scene spec after its file and overrides, so scenes/ needs nothing new.
// Every field is optional: absent keeps the scene spec's value.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "scenes/scene_spec.h"

namespace ffd::eval {

struct WorldEffects {
  std::optional<double> light_scale;          // x, multiplies the sun / all farm lights
  std::optional<double> color_temperature_k;  // K, sun / main light colour (Planckian)
  std::optional<double> sun_elevation_deg;    // deg above the horizon
  std::optional<double> sun_azimuth_deg;      // deg, counter-clockwise from +x
  std::optional<double> fruit_size_scale;     // x, multiplies every fruit radius parameter
  std::string fruit_color = "scene";          // scene | mixed | red | yellow | green
  std::optional<double> leaf_density;         // leaves relative to the default (occlusion)
  std::optional<double> distractor_scale;     // x, multiplies fallen fruit, flowers and spots
};

// Valid fruit_color names.
const std::array<const char*, 5>& FruitColorChoices();

// Linear RGB in [0, 1], largest channel 1, of a black body at `kelvin` (1000 to 40000 K), after
// Tanner Helland's fit to Mitchell Charity's table (6500 K is close to white).
std::array<double, 3> ColorTemperatureToRgb(double kelvin);

// Edits `spec` by the set fields and checks the result (ValidateSceneSpec), naming `name` in
// errors, e.g. a fruit_size_scale that pushes radius_max out of its range.
void ApplyWorldEffects(const WorldEffects& effects, scenes::SceneSpec* spec,
                       const std::string& name);

}  // namespace ffd::eval
