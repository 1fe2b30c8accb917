#include "controller/scan_pattern.h"

#include <cmath>

namespace ffd::controller {

std::vector<ScanWaypoint> SpinScan(const Eigen::Vector3d& centre, int num_headings,
                                   double first_yaw) {
  std::vector<ScanWaypoint> out;
  for (int i = 0; i <= num_headings; ++i) {  // back to the first heading at the end
    out.push_back({centre, std::remainder(first_yaw + 2 * M_PI * i / num_headings, 2 * M_PI)});
  }
  return out;
}

std::vector<ScanWaypoint> RowScan(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                  const Eigen::Vector3d& row_step, int num_rows, double yaw) {
  std::vector<ScanWaypoint> out;
  for (int r = 0; r < num_rows; ++r) {
    const Eigen::Vector3d a = start + r * row_step, b = end + r * row_step;
    out.push_back({r % 2 == 0 ? a : b, yaw});
    out.push_back({r % 2 == 0 ? b : a, yaw});
  }
  return out;
}

}  // namespace ffd::controller
