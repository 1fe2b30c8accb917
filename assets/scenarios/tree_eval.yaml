# The base of detector-only sweeps: one orchard tree with 40 fruit, as render-dataset's tree preset
# (the paper's D_t) renders it, scored on evaluation seeds (never the training scenes). No sensor
# effects of its own; sweeps set them per point.
version: 1
name: tree_eval
scene:
  type: orchard
  overrides: ["orchard.rows=1", "orchard.trees_per_row=1", "orchard.fruit_per_tree=40"]
detector: {name: ffd}
sensor: {gaussian_noise: 0, jpeg_quality: 0}
episodes: {first: 0, count: 8}
