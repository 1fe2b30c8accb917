#include "eval/runner/label_boxes.h"

namespace ffd::eval {

std::vector<GroundTruthBox> LabelBoxes(const scenes::GroundTruth& truth, bool fallen_as_ignore) {
  std::vector<GroundTruthBox> out;
  for (const scenes::FruitLabel& l : truth.fruit) {
    if (l.visible_pixels == 0) continue;
    GroundTruthBox g;
    g.bbox = l.box;
    g.area = l.visible_pixels;
    g.ignore = l.ignore || (fallen_as_ignore && l.on_ground);
    g.visible_fraction = l.visible_fraction;
    g.distance_m = l.distance;
    out.push_back(g);
  }
  return out;
}

}  // namespace ffd::eval
