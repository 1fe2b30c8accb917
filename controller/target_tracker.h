// A multi-target tracker for fruit positions in the world: gated global-nearest-neighbour
// association (greedy on Mahalanobis distance, closest pairs first), a constant-position Kalman
// filter per track, confirmation after repeated hits and deletion after repeated misses, so a
// fruit keeps its identity through frames where the detector misses it. Boxes whose depth could
// not be trusted still give a bearing: a ray from the camera, which updates the track across the
// ray only and counts as seeing it (a real depth camera has holes and mixed depths on most fruit
// at 1.5 m; without bearings the target's track starved and was lost, `ffdtb why`). A track is
// missed only in frames where its fruit should have been seen: in the image and not behind
// something nearer (the yaw turns and the foliage no longer delete tracks of fruit out of view).
#pragma once

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace ffd::controller {

struct TrackerParams {
  double process_noise = 0.01;      // m / sqrt(s), random walk of a fruit (wind, odometry drift)
  double measurement_noise = 0.02;  // m, per axis, at 1 m depth
  double noise_per_metre = 0.01;    // m per m of depth, added to measurement_noise
  double gate_distance = 0.15;      // m, never associate farther than this
  // m, never associate a bearing whose ray passes farther from a track than this: about a fruit's
  // radius, so the ray of a neighbouring fruit (10 cm apart in the farm's trays) cannot pull a
  // track between the two.
  double bearing_gate = 0.04;
  double gate_chi2 = 16.27;       // Mahalanobis^2 gate (3 dof, 99.9 %)
  int confirm_hits = 3;           // hits before a track is confirmed
  int max_misses_tentative = 1;   // frames missed before an unconfirmed track is dropped
  int max_misses_confirmed = 10;  // frames missed before a confirmed track is dropped
};

struct TargetMeasurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world
  double depth = 1;                                    // m, from the camera (sets its noise)
  double score = 0;
};

// A box without a usable depth: the ray from the camera centre through the box centre.
struct BearingMeasurement {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      // m, world, the camera centre
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, world
  double score = 0;
  // m along the ray, the fruit centre's range from the box's size (0: unknown), and the relative
  // difference from a track's range beyond which the box is of another fruit or the track's range
  // is wrong (a bearing must not keep a track at a wrong depth alive).
  double range = 0, range_tolerance = 0.4;
};

// One camera frame for the tracker.
struct TrackerFrame {
  std::vector<TargetMeasurement> measurements;
  std::vector<BearingMeasurement> bearings;  // update the tracks no measurement fed; start none
  // Whether a fruit at this world position should have been detected in this frame; unset:
  // always. A track it says was out of sight is not missed.
  std::function<bool(const Eigen::Vector3d&)> visible;
};

// For each measurement and each bearing of a TrackerFrame, the id of the track it fed (-1: none;
// every measurement feeds one, starting it if need be).
struct TrackerFed {
  std::vector<int> measurements, bearings;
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

  // One camera frame at time t (s). Call it for every frame the detector ran on, with no boxes
  // when it found nothing: that is what counts a miss.
  TrackerFed UpdateFrame(double t, const TrackerFrame& frame);
  // The same with measurements alone; returns the track each fed.
  std::vector<int> Update(double t, const std::vector<TargetMeasurement>& measurements) {
    return UpdateFrame(t, TrackerFrame{measurements, {}, nullptr}).measurements;
  }

  const std::vector<Track>& tracks() const { return tracks_; }
  const Track* Find(int id) const;  // nullptr once deleted
  std::vector<const Track*> Confirmed() const;
  void Clear() { tracks_.clear(); }
  // Deletes one track (e.g. a fruit that was picked).
  void Remove(int id);

 private:
  void UpdateWithBearings(double t, const std::vector<BearingMeasurement>& bearings,
                          std::vector<bool>* track_used, std::vector<int>* bearing_fed);

  TrackerParams params_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
  double last_t_ = -1;
};

}  // namespace ffd::controller
