#include "eval/runner/episode_video.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "eval/effects/image_io.h"
#include "eval/runner/h264_writer.h"

namespace ffd::eval {
namespace {

constexpr int kScale = 2;  // each view shown at 2x: 320x256 boxes are hard to see otherwise

// The onboard view at 2x into `out` (already sized), ground truth magenta, detections green.
void DrawOnboard(const sim::Frame& onboard, const std::vector<ffd::Detection>& detections,
                 const scenes::GroundTruth* truth, cv::Mat out) {
  cv::resize(RgbToBgrMat(onboard), out, out.size(), 0, 0, cv::INTER_NEAREST);
  if (truth) {
    for (const scenes::FruitLabel& l : truth->fruit) {
      if (l.visible_pixels == 0 || l.ignore) continue;
      cv::rectangle(out, cv::Point2d(l.box.x0 * kScale, l.box.y0 * kScale),
                    cv::Point2d(l.box.x1 * kScale, l.box.y1 * kScale), cv::Scalar(255, 0, 255), 1);
    }
  }
  for (const ffd::Detection& d : detections) {
    cv::rectangle(out, cv::Point2d(d.box.x0 * kScale - 2, d.box.y0 * kScale - 2),
                  cv::Point2d(d.box.x1 * kScale + 2, d.box.y1 * kScale + 2), cv::Scalar(0, 255, 0),
                  2);
  }
}

// White text with a black outline, readable on sky and foliage alike.
void Caption(cv::Mat image, const std::string& text) {
  cv::putText(image, text, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(image, text, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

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
  std::unique_ptr<H264Writer> writer;
  cv::Mat canvas;
  std::string path;
};

EpisodeVideo::EpisodeVideo(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const cv::Size size(2 * width * kScale, height * kScale);
  impl_->writer = std::make_unique<H264Writer>(path, size.width, size.height, fps);
  impl_->canvas = cv::Mat(size, CV_8UC3, cv::Scalar(0, 0, 0));
}

EpisodeVideo::~EpisodeVideo() = default;

void EpisodeVideo::Add(const sim::Frame& chase, const sim::Frame& onboard,
                       const std::vector<ffd::Detection>& detections,
                       const scenes::GroundTruth* truth, const std::string& caption) {
  const int w = onboard.width() * kScale, h = onboard.height() * kScale;
  cv::Mat left = impl_->canvas(cv::Rect(0, 0, w, h)), right = impl_->canvas(cv::Rect(w, 0, w, h));
  cv::resize(RgbToBgrMat(chase), left, left.size(), 0, 0, cv::INTER_LINEAR);
  DrawOnboard(onboard, detections, truth, right);
  Caption(impl_->canvas, caption);
  impl_->writer->Write(impl_->canvas);
}

void EpisodeVideo::Finish() { impl_->writer->Close(); }

void EpisodeVideo::SaveLastFrame(const std::string& path) const {
  WriteImageAtomic(path, impl_->canvas);
}

struct FrameSampler::Impl {
  int count = 0;
  int stride = 1;
  std::vector<std::pair<int, cv::Mat>> kept;  // (frame index, picture), in frame order
};

FrameSampler::FrameSampler(int count) : impl_(std::make_unique<Impl>()) {
  if (count < 1) throw std::invalid_argument("sample_frames: must be >= 1 for a FrameSampler");
  impl_->count = count;
}

FrameSampler::~FrameSampler() = default;

void FrameSampler::Offer(int index, double time, const sim::Frame& onboard,
                         const std::vector<ffd::Detection>& detections,
                         const scenes::GroundTruth* truth) {
  Impl& s = *impl_;
  if (index % s.stride != 0) return;
  cv::Mat picture(onboard.height() * kScale, onboard.width() * kScale, CV_8UC3);
  DrawOnboard(onboard, detections, truth, picture);
  char caption[64];
  std::snprintf(caption, sizeof(caption), "frame %d  t %.2f s  %zu boxes", index, time,
                detections.size());
  Caption(picture, caption);
  s.kept.emplace_back(index, picture);
  if (static_cast<int>(s.kept.size()) > 2 * s.count) {
    s.stride *= 2;
    std::vector<std::pair<int, cv::Mat>> thinned;
    for (auto& k : s.kept)
      if (k.first % s.stride == 0) thinned.push_back(std::move(k));
    s.kept = std::move(thinned);
  }
}

std::vector<std::string> FrameSampler::Write(const std::string& dir) const {
  const Impl& s = *impl_;
  const size_t n = s.kept.size(), want = static_cast<size_t>(s.count);
  std::vector<std::string> paths;
  for (size_t i = 0; i < std::min(n, want); ++i) {
    // Evenly over the kept frames, the first and the last included.
    const size_t k = n <= want ? i : (want == 1 ? 0 : (i * (n - 1) + (want - 1) / 2) / (want - 1));
    char name[32];
    std::snprintf(name, sizeof(name), "sample_%06d.png", s.kept[k].first);
    paths.push_back((std::filesystem::path(dir) / name).string());
    WriteImageAtomic(paths.back(), s.kept[k].second);
  }
  return paths;
}

}  // namespace ffd::eval
