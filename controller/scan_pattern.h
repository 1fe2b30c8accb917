// Search patterns for the mission's scan: where to fly, and which way to look, to find fruit.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "controller/mission.h"

namespace ffd::controller {

// Turns on the spot at `centre` through `num_headings` evenly spaced headings starting at
// `first_yaw` (rad), so the forward camera sweeps the whole horizon.
std::vector<ScanWaypoint> SpinScan(const Eigen::Vector3d& centre, int num_headings,
                                   double first_yaw = 0);

// Rows along a canopy face: from `start` to `end` (m, world, the first row), `num_rows` rows
// stepped by `row_step` (m, world, e.g. down in z), flown back and forth, looking at `yaw` (rad).
std::vector<ScanWaypoint> RowScan(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                  const Eigen::Vector3d& row_step, int num_rows, double yaw);

}  // namespace ffd::controller
