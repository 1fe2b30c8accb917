# The CI regression suite: short scenarios, run by `ffdtb regress` against assets/baselines/ci.json.
version: 1
name: ci
alpha: 0.05
ap_margin: 0.05
scenarios:
  - ../ci/orchard_short.yaml
  - ../ci/farm_short.yaml
  - ../ci/farm_short_ffd.yaml
# The shipped FFD on real orchard photos (AppleBBCH81 dataset, CC BY 4.0; assets/data/README.md):
# its AP there is checked against the baseline as in-loop AP is (issue 14).
datasets:
  - name: real_apples_val
    folder: ../../data/real_apples_val
    detector: ffd
    weights: ../../models/ffd_default.safetensors
