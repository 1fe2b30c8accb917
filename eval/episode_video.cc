#include "eval/episode_video.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <stdexcept>

#include "eval/image_io.h"

namespace ffd::eval {
namespace {

constexpr int kScale = 2;  // each view shown at 2x: 320x256 boxes are hard to see otherwise

}  // namespace

sim::CameraSpec ChaseCamera::Follow(const Eigen::Vector3d& position, double yaw) {
  // Looking along the vehicle's heading, 35 degrees to its side, from 2.2 m.
  const double azimuth = yaw * 180 / M_PI + 35;
  if (!started_) {
    lookat_ = position;
    azimuth_deg_ = azimuth;
    started_ = true;
  }
  lookat_ += 0.15 * (position - lookat_);  // first-order smoothing at the camera rate
  azimuth_deg_ += 0.05 * std::remainder(azimuth - azimuth_deg_, 360.0);
  return sim::CameraSpec::Free(lookat_, 2.2, azimuth_deg_, -18);
}

struct EpisodeVideo::Impl {
  cv::VideoWriter writer;
  cv::Mat canvas;
  std::string path;
};

EpisodeVideo::EpisodeVideo(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const cv::Size size(2 * width * kScale, height * kScale);
  impl_->writer.open(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size);
  if (!impl_->writer.isOpened()) {
    throw std::runtime_error("cannot open video " + path +
                             " for writing (OpenCV without an MP4 'mp4v' encoder?)");
  }
  impl_->canvas = cv::Mat(size, CV_8UC3, cv::Scalar(0, 0, 0));
}

EpisodeVideo::~EpisodeVideo() = default;

void EpisodeVideo::Add(const sim::Frame& chase, const sim::Frame& onboard,
                       const std::vector<detector::Detection>& detections,
                       const scenes::GroundTruth* truth, const std::string& caption) {
  const int w = onboard.width() * kScale, h = onboard.height() * kScale;
  cv::Mat left = impl_->canvas(cv::Rect(0, 0, w, h)), right = impl_->canvas(cv::Rect(w, 0, w, h));
  cv::resize(RgbToBgrMat(chase), left, left.size(), 0, 0, cv::INTER_LINEAR);
  cv::resize(RgbToBgrMat(onboard), right, right.size(), 0, 0, cv::INTER_NEAREST);
  if (truth) {
    for (const scenes::FruitLabel& l : truth->fruit) {
      if (l.visible_pixels == 0 || l.ignore) continue;
      cv::rectangle(right, cv::Point2d(l.box[0] * kScale, l.box[1] * kScale),
                    cv::Point2d(l.box[2] * kScale, l.box[3] * kScale), cv::Scalar(255, 0, 255), 1);
    }
  }
  for (const detector::Detection& d : detections) {
    cv::rectangle(right, cv::Point2d(d.box.x0 * kScale - 2, d.box.y0 * kScale - 2),
                  cv::Point2d(d.box.x1 * kScale + 2, d.box.y1 * kScale + 2), cv::Scalar(0, 255, 0),
                  2);
  }
  cv::putText(impl_->canvas, caption, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(impl_->canvas, caption, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  impl_->writer.write(impl_->canvas);
}

void EpisodeVideo::SaveLastFrame(const std::string& path) const {
  WriteImageAtomic(path, impl_->canvas);
}

}  // namespace ffd::eval
