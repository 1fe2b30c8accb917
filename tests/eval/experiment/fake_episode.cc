#include "tests/eval/experiment/fake_episode.h"

#include <algorithm>

#include "eval/experiment/scenario.h"
#include "scenes/rng.h"
#include "scenes/seeds.h"

namespace ffd::eval::testing {

EpisodeFn MakeFakeEpisodeFn(const FakeEpisodeParams& p) {
  return [p](const ResolvedScenario& scenario, uint64_t seed) {
    scenes::Rng rng(scenes::DeriveSeed(seed, "fake_episode"));
    EpisodeRecord r;
    r.target_fruit = scenario.scenario.task.target_fruit;
    r.image_width = 320;
    r.image_height = 256;
    const double success = std::max(
        0.0, p.success_probability - p.noise_penalty * scenario.scenario.sensor.gaussian_noise);
    double t = 0;
    for (int64_t i = 0; i < r.target_fruit; ++i) {
      AttemptSummary a;
      a.start_time = t;
      a.duration = 8 + rng.Uniform(0, 4);
      t += a.duration;
      if (rng.Bernoulli(success)) {
        a.outcome = "success";
        a.success = a.picked = true;
      } else {
        a.outcome = rng.Bernoulli(0.5) ? "missed_grasp" : "slipped";
        a.picked = a.outcome == "slipped";
      }
      r.attempts.push_back(a);
    }
    for (int f = 0; f < p.frames; ++f) {
      FrameRecord frame;
      frame.frame = f;
      frame.time = f / 30.0;
      for (int k = 0; k < p.fruit_per_frame; ++k) {
        const double size = k == 0 ? 7 : rng.Uniform(12, 60);  // one small fruit per frame
        const double x = rng.Uniform(0, 250), y = rng.Uniform(0, 190);
        GroundTruthBox g;
        g.bbox = {x, y, x + size, y + size};
        frame.gt.push_back(g);
        if (rng.Bernoulli(p.box_keep)) {
          Detection d;
          const double dx = rng.Uniform(-0.5, 0.5);
          d.bbox = {x + dx, y, x + size + dx, y + size};
          d.score = rng.Uniform(0.5, 1.0);
          frame.detections.push_back(d);
        }
      }
      Detection fp;  // one false positive per frame
      fp.bbox = {300, 230, 315, 245};
      fp.score = rng.Uniform(0.3, 0.9);
      frame.detections.push_back(fp);
      r.frames.push_back(frame);
      r.detector_latency_ms.push_back(10 + rng.Uniform(0, 5));
    }
    r.sim_time = t;
    r.stage_seconds = {{"step", 0.5 * t}, {"render", 0.2 * t}, {"detect", 0.1 * t}};
    return r;
  };
}

}  // namespace ffd::eval::testing
