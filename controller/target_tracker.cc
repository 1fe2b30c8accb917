#include "controller/target_tracker.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace ffd::controller {

TrackerFed TargetTracker::UpdateFrame(double t, const TrackerFrame& frame) {
  const std::vector<TargetMeasurement>& measurements = frame.measurements;
  TrackerFed out;
  std::vector<int>& fed = out.measurements;
  fed.assign(measurements.size(), -1);
  const double dt = last_t_ < 0 ? 0.0 : std::max(0.0, t - last_t_);
  last_t_ = t;
  const double q = params_.process_noise * params_.process_noise * dt;
  for (Track& track : tracks_) track.covariance += q * Eigen::Matrix3d::Identity();

  auto measurement_cov = [&](const TargetMeasurement& m) {
    const double s =
        params_.measurement_noise + params_.noise_per_metre * std::max(0.0, m.depth - 1);
    return Eigen::Matrix3d(s * s * Eigen::Matrix3d::Identity());
  };

  // Candidate pairs inside both gates, closest (Mahalanobis) first.
  std::vector<std::tuple<double, int, int>> pairs;  // d2, track index, measurement index
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i) {
    for (int j = 0; j < static_cast<int>(measurements.size()); ++j) {
      const Eigen::Vector3d r = measurements[j].position - tracks_[i].position;
      if (r.norm() > params_.gate_distance) continue;
      const Eigen::Matrix3d S = tracks_[i].covariance + measurement_cov(measurements[j]);
      const double d2 = r.dot(S.inverse() * r);
      if (d2 <= params_.gate_chi2) pairs.emplace_back(d2, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), meas_used(measurements.size(), false);
  for (const auto& [d2, i, j] : pairs) {
    if (track_used[i] || meas_used[j]) continue;
    track_used[i] = meas_used[j] = true;
    Track& track = tracks_[i];
    fed[j] = track.id;
    const TargetMeasurement& m = measurements[j];
    // Kalman update, identity measurement model.
    const Eigen::Matrix3d S = track.covariance + measurement_cov(m);
    const Eigen::Matrix3d K = track.covariance * S.inverse();
    track.position += K * (m.position - track.position);
    track.covariance = (Eigen::Matrix3d::Identity() - K) * track.covariance;
    track.hits += 1;
    track.misses = 0;
    track.score += (m.score - track.score) / std::min(track.hits, 10);
    track.last_seen = t;
    if (track.hits >= params_.confirm_hits) track.confirmed = true;
  }
  UpdateWithBearings(t, frame.bearings, &track_used, &out.bearings);
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!track_used[i] && (!frame.visible || frame.visible(tracks_[i].position)))
      tracks_[i].misses += 1;
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& track) {
                                 return track.misses > (track.confirmed
                                                            ? params_.max_misses_confirmed
                                                            : params_.max_misses_tentative);
                               }),
                tracks_.end());
  for (size_t j = 0; j < measurements.size(); ++j) {
    if (meas_used[j]) continue;
    Track track;
    track.id = next_id_++;
    track.position = measurements[j].position;
    track.covariance = measurement_cov(measurements[j]);
    track.hits = 1;
    track.score = measurements[j].score;
    track.last_seen = t;
    track.confirmed = params_.confirm_hits <= 1;
    fed[j] = track.id;
    tracks_.push_back(track);
  }
  return out;
}

void TargetTracker::UpdateWithBearings(double t, const std::vector<BearingMeasurement>& bearings,
                                       std::vector<bool>* track_used,
                                       std::vector<int>* bearing_fed) {
  bearing_fed->assign(bearings.size(), -1);
  // Each ray against each track no 3-D measurement fed: the residual is the track's offset
  // across the ray, with the measurement's noise across it (at the track's range) and none
  // along it, so the update moves the track onto the ray and leaves its range.
  // d2, track index, bearing index, the track's range along the ray, the noise across it there
  std::vector<std::tuple<double, int, int, double, double>> pairs;
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i) {
    if ((*track_used)[i]) continue;
    for (int j = 0; j < static_cast<int>(bearings.size()); ++j) {
      const BearingMeasurement& b = bearings[j];
      const double range = (tracks_[i].position - b.origin).dot(b.direction);
      if (range <= 0) continue;
      if (b.range > 0 && std::abs(range - b.range) > b.range_tolerance * b.range) continue;
      const Eigen::Vector3d across = b.origin + range * b.direction - tracks_[i].position;
      if (across.norm() > params_.bearing_gate) continue;
      const double s =
          params_.measurement_noise + params_.noise_per_metre * std::max(0.0, range - 1);
      const Eigen::Matrix3d across_projector =
          Eigen::Matrix3d::Identity() - b.direction * b.direction.transpose();
      const Eigen::Matrix3d P = across_projector * tracks_[i].covariance * across_projector;
      const double d2 = across.squaredNorm() / (s * s + P.trace() / 2);
      if (d2 <= params_.gate_chi2) pairs.emplace_back(d2, i, j, range, s);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> bearing_used(bearings.size(), false);
  for (const auto& [d2, i, j, range, s] : pairs) {
    if ((*track_used)[i] || bearing_used[j]) continue;
    (*track_used)[i] = bearing_used[j] = true;
    Track& track = tracks_[i];
    const BearingMeasurement& b = bearings[j];
    // A 2-D measurement across the ray: the track's offset from the ray along two unit vectors
    // normal to it. (A 3-D update with a 1 km variance along the ray, as before, inverted a matrix
    // of condition 1e9 whose determinant cancels from products of 1e18: its gain came out near
    // 1000 and a track jumped 17 m, orchard seed 698206.) Joseph form, so the covariance stays
    // symmetric and positive.
    Eigen::Matrix<double, 2, 3> H;
    H.row(0) = b.direction.unitOrthogonal().transpose();
    H.row(1) = b.direction.cross(H.row(0).transpose()).transpose();
    const Eigen::Matrix2d R = s * s * Eigen::Matrix2d::Identity();
    const Eigen::Matrix3d& P = track.covariance;
    const Eigen::Matrix<double, 3, 2> K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
    track.position += K * (H * (b.origin + range * b.direction - track.position));
    const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
    const Eigen::Matrix3d joseph = I_KH * P * I_KH.transpose() + K * R * K.transpose();
    track.covariance = (joseph + joseph.transpose()) / 2;
    track.misses = 0;
    track.last_seen = t;
    track.score += (b.score - track.score) / std::min(std::max(track.hits, 1), 10);
    (*bearing_fed)[j] = track.id;
  }
}

const Track* TargetTracker::Find(int id) const {
  for (const Track& track : tracks_) {
    if (track.id == id) return &track;
  }
  return nullptr;
}

std::vector<const Track*> TargetTracker::Confirmed() const {
  std::vector<const Track*> out;
  for (const Track& track : tracks_) {
    if (track.confirmed) out.push_back(&track);
  }
  return out;
}

void TargetTracker::Remove(int id) {
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [id](const Track& track) { return track.id == id; }),
                tracks_.end());
}

}  // namespace ffd::controller
