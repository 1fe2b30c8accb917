// Output folders of a run, a sweep and a gate made with the fake episode
// (tests/eval/experiment/fake_episode.h: plumbing only, its numbers mean nothing), each with its
// report.html: for the report tests and the browser check.
#pragma once

#include <string>

namespace ffd::eval::testing {

// A random sweep definition over two condition axes: success falls with sensor.gaussian_noise
// (the fake episode's penalty), world.light_scale changes nothing the fake looks at.
std::string PlantedSweepYaml(int samples, int seeds);

// Writes `dir`/base.yaml, `dir`/run/, `dir`/sweep/ and `dir`/gate/ (each with report.html).
void WriteFakeOutputs(const std::string& dir);

}  // namespace ffd::eval::testing
