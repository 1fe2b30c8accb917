// One detector output as the controller consumes it (eval adapts the Detector's type to this).
#pragma once

namespace ffd::controller {

struct Detection {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px, continuous image coordinates, row 0 at the top
  double score = 0;                       // confidence in [0, 1]
};

}  // namespace ffd::controller
