# Detector choice under occlusion: every registered detector x leaf density.
version: 1
name: detector_choice
base: ../farm_pick.yaml
axes:
  detector.name: [color, ffd, oracle]
  world.leaf_density: [0.5, 1.0, 2.0]
seeds: {first: 100, count: 3}
