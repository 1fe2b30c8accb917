# CI: a short farm pick, 4 episodes x 3 fruit (12 attempts), one fixed scene.
version: 1
name: farm_short
scene: {type: farm, seed: 100, overrides: ["farm.racks=1", "fruit.max_pickable=20"]}
detector: {name: ffd}
task: {target_fruit: 3, time_limit: 90}
episodes: {seeds: [100, 101, 102, 103]}
