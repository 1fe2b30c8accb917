# Detector-only: AP of the shipped FFD, the colour baseline and the oracle against Gaussian read
# noise, on 8 evaluation scenes x 4 views = 32 rendered images per noise level (docs/results.md,
# "Detector robustness"). Every detector sees the same images at each level.
version: 1
name: detector_noise
base: ../tree_eval.yaml
detectors:
  - {name: ffd}
  - {name: color}
  - {name: oracle}
eval_set: {preset: tree, views_per_scene: 4}
axes:
  sensor.gaussian_noise: [0, 5, 10, 20, 35, 50]
seeds: {first: 0, count: 8}
