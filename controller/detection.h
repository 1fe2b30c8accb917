// What the controller made of one detection (the base's Detection, common/box.h), for the frame
// logs.
#pragma once

#include "common/box.h"

namespace ffd::controller {

struct BoxDiagnostic {
  // "accepted", "below_score", "duplicate" (of a higher-scored box, DuplicateBoxes), or the
  // LocalisationStatus that refused it
  const char* status = "";
  int track_id = -1;     // the track it fed; -1 when none
  bool bearing = false;  // refused for its depth, it fed track_id as a bearing only
  bool layered = false;  // accepted at the depth of its farthest layer (a leaf across its centre)
};

}  // namespace ffd::controller
