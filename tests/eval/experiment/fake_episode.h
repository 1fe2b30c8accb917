// A deterministic fake EpisodeFn: a test fixture for the scenario, sweep and regression plumbing
// only. Its numbers mean nothing about the testbed and are never shipped as results.
#pragma once

#include "eval/experiment/episode_record.h"

namespace ffd::eval::testing {

struct FakeEpisodeParams {
  double success_probability = 0.7;  // per attempt, before the noise penalty below
  double noise_penalty = 0.02;       // success probability lost per DN of sensor.gaussian_noise
  double box_keep = 0.9;             // fraction of ground-truth boxes the fake detector finds
  int frames = 6;                    // frames per episode
  int fruit_per_frame = 5;
};

// Seeded by the episode seed only (and the scenario's fields named above): the same inputs give
// the same record on every thread.
EpisodeFn MakeFakeEpisodeFn(const FakeEpisodeParams& params = {});

}  // namespace ffd::eval::testing
