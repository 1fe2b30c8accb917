// Detector-only sweeps (eval/experiment/sweep.h, `detectors:`): the DetectorSetFn that renders one
// run's evaluation images and scores every listed detector on them, without controller or physics.
//
// A run (point, seed) renders eval_set.views_per_scene views of the scene of the seed
// (ResolvedScenario::SceneSeed; the scene spec after its file, overrides and the point's world
// effects, every fruit static) from scenes::DatasetViewpoint of the preset, at the preset's
// resolution, labels them as `ffdtb render-dataset` does (every fruit with visible pixels, mask
// area, slivers ignored), applies the point's sensor effects (no motion: no motion blur; noise
// seed DeriveSeed(scene seed, "sensor", view), the same at every point) and runs each detector on
// the same images: boxes sorted by score, the best 100 per image kept, as `ffdtb detect` does.
// The oracle is handed the non-ignored boxes. Each detector's record holds the frames (ground
// truth and its boxes) and per-image latency; a detector that throws gets an "exception" record
// and the others go on.
#pragma once

#include "eval/experiment/sweep.h"

namespace ffd::eval {

DetectorSetFn MakeDetectorSetFn();

}  // namespace ffd::eval
