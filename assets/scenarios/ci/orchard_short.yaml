# CI: a short orchard pick, 4 episodes x 3 fruit (12 attempts), one fixed scene.
version: 1
name: orchard_short
scene: {type: orchard, seed: 0, overrides: ["orchard.rows=1", "orchard.trees_per_row=2", "fruit.max_pickable=20"]}
detector: {name: ffd}
task: {target_fruit: 3, time_limit: 90}
episodes: {seeds: [0, 1, 2, 3]}
