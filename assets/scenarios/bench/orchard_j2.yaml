# Issue 18's two-at-a-time figure: `ffdtb run assets/scenarios/bench/orchard_j2.yaml -j 2`, each episode's
# real-time factor from episodes.jsonl's sim_time and stage_seconds (docs/benchmarks.md, "Re-measured
# on the idle machine"). Seeds drawn with Python's secrets on 2026-12-18.
version: 1
name: orchard_j2
scene:
  type: orchard
  overrides: ["fruit.max_pickable=40"]
vehicle: {spawn: 0}
detector: {name: ffd, score_threshold: 0.3}
task: {target_fruit: 4, time_limit: 120}
episodes: {first: 540862, count: 4}
