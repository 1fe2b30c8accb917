# Issue 17's count for the oracle: realistic sensing (the defaults), the farm of
# farm_ffd_realistic.yaml, 4 fruit an episode, fresh seeds (controller/README.md, "100 attempts
# with the oracle").
version: 1
name: farm_oracle_100
scene:
  type: farm
  overrides: ["farm.tiers=3"]
vehicle: {spawn: 0}
detector: {name: oracle}
task: {target_fruit: 4, time_limit: 120}
episodes: {first: 781700, count: 13}
