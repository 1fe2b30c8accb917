# CI: a short farm pick with the colour detector (a real detector's AP and its picks in the loop),
# one rack, 4 episodes x 2 fruit (8 attempts), a new scene each episode.
version: 1
name: farm_short
scene: {type: farm, overrides: ["farm.racks=1", "fruit.max_pickable=20"]}
detector: {name: color}
task: {target_fruit: 2, time_limit: 45}
episodes: {seeds: [100, 101, 102, 103]}
