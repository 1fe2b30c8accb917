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
task: {target_fruit: 4, time_limit: 120}
episodes: {first: 698193, count: 14}
