# CI: the farm_short pick with the shipped FFD weights (assets/models/ffd_default.safetensors, CPU,
# OpenCV dnn): the trained detector's in-loop AP and its picks, so a change to the model, its
# export or the inference path that costs grasps fails the gate. 4 episodes x 2 fruit.
version: 1
name: farm_short_ffd
scene: {type: farm, overrides: ["farm.racks=1", "fruit.max_pickable=20"]}
detector: {name: ffd}
task: {target_fruit: 2, time_limit: 45}
episodes: {seeds: [100, 101, 102, 103]}
