# CI: one short orchard pick, two episodes, fixed scene.
version: 1
name: orchard_short
scene: {type: orchard, seed: 0, overrides: ["orchard.rows=1", "orchard.trees_per_row=2", "fruit.max_pickable=20"]}
detector: {name: ffd}
task: {target_fruit: 1, time_limit: 45}
episodes: {seeds: [0, 1]}
