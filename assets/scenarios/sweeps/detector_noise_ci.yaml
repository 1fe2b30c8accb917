# CI-sized detector-only sweep (tests/eval/tool/cli_detector_sweep_test.cc, scripts/slurm_localhost.sh):
# the oracle and the colour baseline at no noise and at the strongest read noise, 2 scenes x 2 views.
version: 1
name: detector_noise_ci
base: ../tree_eval.yaml
detectors:
  - {name: oracle}
  - {name: color}
eval_set: {preset: tree, views_per_scene: 2}
axes:
  sensor.gaussian_noise: [0, 50]
seeds: {first: 0, count: 2}
