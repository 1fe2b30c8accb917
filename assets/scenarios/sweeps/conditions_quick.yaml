# Which conditions predict grasp failure, quickly: 8 random draws of read noise, wind and light
# over the CI's one-rack farm with the colour detector (2 fruit, 45 s each). Then
# `ffdtb sensitivity out/sweeps/conditions_quick` (docs/scenarios.md, "Sensitivity"); too few
# episodes for narrow intervals: a demonstration, the README's screenshot.
version: 1
name: conditions_quick
base: ../ci/farm_short.yaml
mode: random
samples: 8
sample_seed: 1
axes:
  sensor.gaussian_noise: {uniform: [0, 30]}
  wind.mean_speed: {uniform: [0, 6]}
  world.light_scale: {uniform: [0.5, 1.5]}
seeds: [100]
