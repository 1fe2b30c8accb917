# Random sampling of light and wind conditions: 12 draws, two seeds each.
version: 1
name: light_random
base: ../orchard_pick.yaml
mode: random
samples: 12
sample_seed: 7
axes:
  world.light_scale: {uniform: [0.3, 1.6]}
  world.color_temperature_k: [3000, 5000, 6500, 9000]
  wind.mean_speed: {start: 0, stop: 6, step: 2}
seeds: [0, 1]
