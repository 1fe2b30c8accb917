# The ideal-sensing twin of farm_oracle_100.yaml (only sensing.ideal differs): the oracle, 4 fruit
# an episode (controller/README.md, "100 attempts with the oracle").
version: 1
name: farm_oracle_100_ideal
scene:
  type: farm
  overrides: ["farm.tiers=3"]
vehicle: {spawn: 0}
detector: {name: oracle}
sensing: {ideal: true}
# 180 s: routed attempts take 20-25 s, and at 120 s fourth attempts were cut off (timeouts).
task: {target_fruit: 4, time_limit: 180}
episodes: {first: 418151, count: 13}
