# The training recipe of the shipped FFD (paper, "Training Hyperparameters" and "Comprehensive Data
# Augmentation"); datasets, iterations and out_dir come from the command line
# (scripts/device_train.sh, docs/results.md). Every key: `ffdtb train --print-config` and
# docs/detector.md.
lr: 1e-3
min_lr: 0
weight_decay: 1e-4
adam_beta1: 0.9
adam_beta2: 0.99
seed: 1
# Plain cross-entropy (issue 14): the paper's 0.1 background weight inflated every score, so
# noise boxes filled the top 100 and the in-loop thresholds meant nothing.
background_weight: 1.0
box_weight: 1.0
matcher: tiled
mirror: true
augment_colour_p: 0.4
augment_rotate_deg: 10
augment_translate_px: 50
augment_scale: 0.2
# The real camera's look at training time (detector/augment.h): blur, motion blur, exposure,
# noise and JPEG, each with this probability.
augment_sensor_p: 0.5
# Read noise up to 24 DN: the detector-noise sweep asks FFD to hold up to 20 DN.
augment_noise_dn: 24
synthesis_p: 0.5
synthesis_max_instances: 100
progress: true
model:
  # 16 px tiles with the paper's N_g for that tile size (its tile-size table: 1600 queries at
  # 320x256, 5 per tile; N_g = 10 at 32 px). The model shipped before had N_g = 10 at 16 px.
  tile_size: 16
  queries_per_tile: 5
