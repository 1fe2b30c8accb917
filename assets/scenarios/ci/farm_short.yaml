# CI: one short farm pick, two episodes, fixed scene.
version: 1
name: farm_short
scene: {type: farm, seed: 100, overrides: ["farm.racks=1", "fruit.max_pickable=20"]}
detector: {name: ffd}
task: {target_fruit: 1, time_limit: 45}
episodes: {seeds: [100, 101]}
