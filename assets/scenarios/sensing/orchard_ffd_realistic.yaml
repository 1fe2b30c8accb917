# Issue 17's count: the shipped FFD with realistic sensing (the defaults), 4 fruit an episode
# (controller/README.md, "100 attempts with the shipped FFD").
version: 1
name: orchard_ffd_realistic
scene:
  type: orchard
  overrides: ["fruit.max_pickable=40"]
vehicle: {spawn: 0}
detector: {name: ffd, score_threshold: 0.3}
# 180 s: routed attempts take 20-25 s, and at 120 s fourth attempts were cut off (timeouts).
task: {target_fruit: 4, time_limit: 180}
episodes: {first: 177016, count: 14}
