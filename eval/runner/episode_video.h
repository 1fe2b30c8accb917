// The episode's video, for a person to watch what happened: a chase camera following the vehicle
// (left) beside the onboard view with the detector's boxes (green) and the ground-truth boxes
// (magenta, when labelled) drawn (right), each shown at 2x, one H.264 MP4 at the camera rate
// (eval/runner/h264_writer.h: browsers play it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/box.h"
#include "scenes/label.h"
#include "sim/frame.h"
#include "sim/renderer.h"

namespace ffd::eval {

// A free camera behind and to the side of the vehicle, smoothed so it does not shake with it.
class ChaseCamera {
 public:
  // `position`: m, vehicle body origin; `yaw`: rad, its heading.
  sim::CameraSpec Follow(const Eigen::Vector3d& position, double yaw);

 private:
  bool started_ = false;
  Eigen::Vector3d lookat_ = Eigen::Vector3d::Zero();
  double azimuth_deg_ = 0;
};

class EpisodeVideo {
 public:
  // Opens `path` for frames of two `width` x `height` views; throws naming the path when ffmpeg
  // cannot be started. The file is complete (and under its name) only after Finish().
  EpisodeVideo(const std::string& path, int width, int height, double fps);
  ~EpisodeVideo();

  // Adds one frame; `truth` may be null. `caption`: a line of text (time, phase).
  void Add(const sim::Frame& chase, const sim::Frame& onboard,
           const std::vector<ffd::Detection>& detections, const scenes::GroundTruth* truth,
           const std::string& caption);
  // Ends the video; throws when encoding failed.
  void Finish();
  // Writes the last frame added as a PNG (docs, checks).
  void SaveLastFrame(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// `count` onboard frames with their boxes drawn (as in the video's right half), evenly spaced over
// an episode whose length is not known in advance: every `stride`-th frame is kept, and when more
// than 2 x count are kept, every other one is dropped and the stride doubles. At the end `count`
// of the kept frames (between count and 2 x count once the episode has that many) are chosen
// evenly and written as PNG. Memory: at most 2 x count pictures at 2x the camera size (about
// 1 MB each at 320x256), hence the scenario's limit of 100.
class FrameSampler {
 public:
  explicit FrameSampler(int count);
  ~FrameSampler();

  // Frames must be offered in order, index 0, 1, 2, ...; `truth` may be null.
  void Offer(int index, double time, const sim::Frame& onboard,
             const std::vector<ffd::Detection>& detections, const scenes::GroundTruth* truth);
  // Writes the chosen frames as `dir`/sample_<frame, 6 digits>.png; returns their paths.
  std::vector<std::string> Write(const std::string& dir) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffd::eval
