# Grid: read noise x detector score threshold, three seeds per point (4 x 3 x 3 = 36 episodes).
version: 1
name: noise_threshold
base: ../orchard_pick.yaml
mode: grid
axes:
  sensor.gaussian_noise: [0, 4, 8, 16]
  detector.score_threshold: {start: 0.1, stop: 0.5, step: 0.2}
seeds: {first: 0, count: 3}
