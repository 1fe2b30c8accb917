// One detector output as the controller consumes it (eval adapts the Detector's type to this).
#pragma once

namespace ffd::controller {

struct Detection {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px, continuous image coordinates, row 0 at the top
  double score = 0;                       // confidence in [0, 1]
};

// What the controller made of one detection, for the frame logs.
struct BoxDiagnostic {
  const char* status = "";  // "accepted", "below_score", or the LocalisationStatus that refused it
  int track_id = -1;        // the track it fed; -1 when none
  bool bearing = false;     // refused for its depth, it fed track_id as a bearing only
};

}  // namespace ffd::controller
