// When a detector's output reaches the controller, as on the real vehicle: the frame captured at
// time t goes to the detector (transfer), is inferred (inference, with jitter), and its boxes
// arrive at t + transfer + inference + return transfer. A detector still busy with an earlier
// frame drops the new one. The controller gets each result with its capture time, so it can use
// the pose at capture rather than the pose on arrival.
//
// Defaults: the paper's FFD on the vehicle's Jetson (ffd_paper.tex, "about 10 ms" per frame)
// plus a USB3 frame transfer and the boxes' way back.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>

#include "scenes/rng.h"

namespace ffd::eval {

struct DetectionLatencyParams {
  bool ideal = false;        // true: boxes reach the controller in the frame's own tick
  double inference = 0.010;  // s, per frame on the onboard computer (the paper's Jetson figure)
  double jitter = 0.0015;    // s, standard deviation of the inference time
  double transfer = 0.004;   // s, 320x256 RGB-D over USB3 plus the boxes back
};

// Checks ranges (finite, >= 0) and throws std::invalid_argument naming the field.
void ValidateDetectionLatency(const DetectionLatencyParams& params);

template <class Result>
class DetectionLatency {
 public:
  DetectionLatency(const DetectionLatencyParams& params, std::uint64_t seed)
      : params_(params), rng_(seed) {
    ValidateDetectionLatency(params);
  }

  // A frame captured at `capture_time` (non-decreasing). True when the detector takes it; false
  // when it is still busy and the frame is dropped.
  bool Accepts(double capture_time) {
    if (params_.ideal) return true;
    if (capture_time < busy_until_) {
      ++dropped_;
      return false;
    }
    return true;
  }

  // The detector's result for the frame it accepted at `capture_time`.
  void Push(double capture_time, Result result) {
    double arrival = capture_time;
    if (!params_.ideal) {
      double inference = params_.inference + params_.jitter * rng_.Normal();
      if (inference < 0.25 * params_.inference) inference = 0.25 * params_.inference;
      const double start = capture_time + 0.5 * params_.transfer;
      busy_until_ = start + inference;
      arrival = busy_until_ + 0.5 * params_.transfer;
      latency_sum_ += arrival - capture_time;
    }
    ++processed_;
    pending_.push_back({arrival, {capture_time, std::move(result)}});
  }

  // Pops the oldest result that has arrived by `now`, if any, with its capture time.
  bool Pop(double now, double* capture_time, Result* result) {
    if (pending_.empty() || pending_.front().first > now + 1e-12) return false;
    *capture_time = pending_.front().second.first;
    *result = std::move(pending_.front().second.second);
    pending_.pop_front();
    return true;
  }

  std::int64_t processed() const { return processed_; }
  std::int64_t dropped() const { return dropped_; }
  double mean_latency() const { return processed_ > 0 ? latency_sum_ / processed_ : 0.0; }

 private:
  DetectionLatencyParams params_;
  scenes::Rng rng_;
  double busy_until_ = -1e300;
  std::deque<std::pair<double, std::pair<double, Result>>> pending_;  // arrival, (capture, result)
  std::int64_t processed_ = 0, dropped_ = 0;
  double latency_sum_ = 0;
};

}  // namespace ffd::eval
