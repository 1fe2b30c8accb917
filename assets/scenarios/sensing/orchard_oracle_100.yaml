# Issue 17's count for the oracle: realistic sensing (the defaults), the orchard of
# orchard_ffd_realistic.yaml, 4 fruit an episode, fresh seeds (controller/README.md, "100 attempts
# with the oracle").
version: 1
name: orchard_oracle_100
scene:
  type: orchard
  overrides: ["fruit.max_pickable=40"]
vehicle: {spawn: 0}
detector: {name: oracle}
# 180 s: routed attempts take 20-25 s, and at 120 s fourth attempts were cut off (timeouts).
task: {target_fruit: 4, time_limit: 180}
episodes: {first: 421853, count: 14}
