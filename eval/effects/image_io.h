// Writing frames as images people can look at: RGB as is, depth and segmentation false-coloured.
// Files are written to a temporary name and renamed, so a failed write leaves nothing half done.
#pragma once

#include <opencv2/core.hpp>

#include <string>

#include "sim/frame.h"

namespace ffd::eval {

cv::Mat RgbToBgrMat(const sim::Frame& frame);
// Depth in metres to a colour map (near = warm), black where nothing was hit.
cv::Mat DepthToColorMat(const sim::Frame& frame);
// Geom ids to distinct colours (a hash of the id), black for background.
cv::Mat SegmentationToColorMat(const sim::Frame& frame);

// Writes `image` (BGR or grey) as PNG/JPEG by extension; throws std::runtime_error naming the path.
void WriteImageAtomic(const std::string& path, const cv::Mat& image);

}  // namespace ffd::eval
