# Pick three fruit from the vertical farm's racks under LED light; five episodes.
version: 1
name: farm_pick
scene:
  type: farm
  overrides: ["farm.tiers=3"]
vehicle: {spawn: 0}
detector: {name: ffd, score_threshold: 0.3}
sensor: {gaussian_noise: 1.0}
task: {target_fruit: 3, time_limit: 120}
episodes: {first: 100, count: 5}
record: {sample_frames: 4}
