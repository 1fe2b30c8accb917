# Pick three apples in the default orchard with FFD; five episodes (scene seed = episode seed).
version: 1
name: orchard_pick
scene:
  type: orchard
  overrides: ["fruit.max_pickable=40"]
vehicle: {spawn: 0}
detector: {name: ffd, score_threshold: 0.3}
sensor: {gaussian_noise: 1.0, jpeg_quality: 0}
task: {target_fruit: 3, time_limit: 120}
episodes: {first: 0, count: 5}
record: {video: false, sample_frames: 4}
