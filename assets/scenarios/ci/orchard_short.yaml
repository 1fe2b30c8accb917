# CI: a short orchard pick with the oracle (the controller's share of a regression), one tree per
# scene, 4 episodes x 3 fruit (12 attempts), a new scene each episode.
version: 1
name: orchard_short
scene: {type: orchard, overrides: ["orchard.rows=1", "orchard.trees_per_row=1", "orchard.background_trees=0", "fruit.max_pickable=20"]}
detector: {name: oracle}
task: {target_fruit: 3, time_limit: 60}
episodes: {seeds: [1, 2, 3, 4]}
