// A multi-target tracker for fruit positions in the world: gated global-nearest-neighbour
// association (greedy on Mahalanobis distance, closest pairs first), a constant-position Kalman
// filter per track, confirmation after repeated hits and deletion after repeated misses, so a
// fruit keeps its identity through frames where the detector misses it.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace ffd::controller {

struct TrackerParams {
  double process_noise = 0.01;      // m / sqrt(s), random walk of a fruit (wind, odometry drift)
  double measurement_noise = 0.02;  // m, per axis, at 1 m depth
  double noise_per_metre = 0.01;    // m per m of depth, added to measurement_noise
  double gate_distance = 0.15;      // m, never associate farther than this
  double gate_chi2 = 16.27;         // Mahalanobis^2 gate (3 dof, 99.9 %)
  int confirm_hits = 3;             // hits before a track is confirmed
  int max_misses_tentative = 1;     // frames missed before an unconfirmed track is dropped
  int max_misses_confirmed = 10;    // frames missed before a confirmed track is dropped
};

struct TargetMeasurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world
  double depth = 1;                                    // m, from the camera (sets its noise)
  double score = 0;
};

struct Track {
  int id = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m, world
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 1e-2;  // m^2
  int hits = 0;                                                     // frames associated, in total
  int misses = 0;                                                   // consecutive frames missed
  bool confirmed = false;
  double score = 0;       // running mean of associated detection scores
  double last_seen = -1;  // s
};

class TargetTracker {
 public:
  explicit TargetTracker(const TrackerParams& params = {}) : params_(params) {}

  // One camera frame's measurements at time t (s). Call it for every frame the detector ran on,
  // with an empty list when it found nothing: that is what counts a miss. Returns, for each
  // measurement, the id of the track it fed (an existing one or the one it started).
  std::vector<int> Update(double t, const std::vector<TargetMeasurement>& measurements);

  const std::vector<Track>& tracks() const { return tracks_; }
  const Track* Find(int id) const;  // nullptr once deleted
  std::vector<const Track*> Confirmed() const;
  void Clear() { tracks_.clear(); }
  // Deletes one track (e.g. a fruit that was picked).
  void Remove(int id);

 private:
  TrackerParams params_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
  double last_t_ = -1;
};

}  // namespace ffd::controller
