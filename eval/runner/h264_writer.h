// H.264 MP4 files that browsers play: raw BGR frames piped to an `ffmpeg` process (Debian's
// ffmpeg has libx264; OpenCV's own writers here give MPEG-4 Part 2, which browsers do not play).
// The file appears under its name only when Close() succeeds; until then it is `path`.part, and
// a writer destroyed without Close() (an episode that threw) stops ffmpeg and removes it.
#pragma once

#include <sys/types.h>

#include <opencv2/core.hpp>

#include <string>

namespace ffd::eval {

struct H264Options {
  int crf = 30;                     // x264 constant rate factor: 0 lossless .. 51 worst
  std::string preset = "veryfast";  // x264 speed preset
  std::string ffmpeg = "ffmpeg";    // executable, looked up on PATH
};

class H264Writer {
 public:
  // Starts ffmpeg for `width` x `height` frames (both even) at `fps`; throws std::runtime_error
  // naming `path` when ffmpeg cannot be started.
  H264Writer(const std::string& path, int width, int height, double fps,
             const H264Options& options = {});
  ~H264Writer();
  H264Writer(const H264Writer&) = delete;
  H264Writer& operator=(const H264Writer&) = delete;

  // One frame, CV_8UC3 BGR of the size given; throws when ffmpeg has stopped reading.
  void Write(const cv::Mat& bgr);
  // Ends the stream, waits for ffmpeg and renames the file into place; throws naming the path
  // and ffmpeg's exit status when encoding failed (the partial file is removed).
  void Close();

 private:
  void Abort();

  std::string path_, part_;
  int width_ = 0, height_ = 0;
  int pipe_ = -1;  // write end of ffmpeg's stdin
  pid_t pid_ = -1;
};

}  // namespace ffd::eval
