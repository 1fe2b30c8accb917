// Evaluation ground truth from a rendered frame's labels (scenes::Labeler), shared by the episode
// loop's in-loop AP and the detector-only sweeps.
#ifndef FFD_EVAL_LABEL_BOXES_H_
#define FFD_EVAL_LABEL_BOXES_H_

#include <vector>

#include "eval/metrics/detection_types.h"
#include "scenes/label.h"

namespace ffd::eval {

// Every fruit with a visible pixel, its mask area for the size buckets; slivers are ignore
// regions, as in render-dataset's COCO files. With `fallen_as_ignore`, fruit on the ground are
// ignore regions too (not picking targets, and not what the oracle reports).
std::vector<GroundTruthBox> LabelBoxes(const scenes::GroundTruth& truth, bool fallen_as_ignore);

}  // namespace ffd::eval

#endif  // FFD_EVAL_LABEL_BOXES_H_
