# The CI regression suite: short scenarios, run by `ffdtb regress` against assets/baselines/ci.json.
version: 1
name: ci
alpha: 0.05
ap_margin: 0.05
scenarios:
  - ../ci/orchard_short.yaml
  - ../ci/farm_short.yaml
  - ../ci/farm_short_ffd.yaml
