# The cost of realistic sensing (docs/sensing.md): the oracle picking four fruit in the farm on
# seeds drawn after the last sensing change, sensing ideal; its twin differs only in sensing.ideal.
version: 1
name: farm_oracle_ideal
scene:
  type: farm
  overrides: ["farm.tiers=3"]
vehicle: {spawn: 0}
detector: {name: oracle}
sensing: {ideal: true}
task: {target_fruit: 4, time_limit: 150}
episodes: {first: 343847, count: 4}
