// Constant-velocity Kalman tracks of clusters, greedy Mahalanobis association.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/tracking.hpp"

namespace hybridnav::mapping {
namespace {

void requirePositive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw core::InputError(field + " must be positive, got " + std::to_string(v));
}

Eigen::Vector4d stateOf(const Track& t) {
  return {t.position.x, t.position.y, t.velocity.x, t.velocity.y};
}

void setState(Track& t, const Eigen::Vector4d& x) {
  t.position = {x[0], x[1]};
  t.velocity = {x[2], x[3]};
}

/// The innovation covariance of a position measurement: H P H' + R.
Eigen::Matrix2d innovationCovariance(const Track& t, double measurement_std) {
  return t.covariance.topLeftCorner<2, 2>() +
         measurement_std * measurement_std * Eigen::Matrix2d::Identity();
}

}  // namespace

void TrackerConfig::validate() const {
  requirePositive(acceleration_std, "tracker.acceleration_std");
  requirePositive(measurement_std, "tracker.measurement_std");
  if (!(spacing_noise >= 0.0) || !std::isfinite(spacing_noise))
    throw core::InputError("tracker.spacing_noise must be >= 0, got " +
                           std::to_string(spacing_noise));
  requirePositive(occluded_std, "tracker.occluded_std");
  requirePositive(initial_velocity_std, "tracker.initial_velocity_std");
  requirePositive(gate, "tracker.gate");
  requirePositive(max_coast_time, "tracker.max_coast_time");
  if (confirm_hits < 1)
    throw core::InputError("tracker.confirm_hits must be >= 1, got " +
                           std::to_string(confirm_hits));
  if (max_misses < 1)
    throw core::InputError("tracker.max_misses must be >= 1, got " + std::to_string(max_misses));
  if (!(radius_smoothing > 0.0 && radius_smoothing <= 1.0))
    throw core::InputError("tracker.radius_smoothing must be in (0, 1], got " +
                           std::to_string(radius_smoothing));
}

ObstacleTracker::ObstacleTracker(TrackerConfig config) : config_(config) {
  config_.validate();
}

void ObstacleTracker::reset() {
  tracks_.clear();
  time_.reset();
}

void ObstacleTracker::predictTrack(Track& track, double dt, double acceleration_std) {
  if (dt <= 0.0) return;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  // Discrete white-noise acceleration: a constant acceleration of variance q over each step.
  const double q = acceleration_std * acceleration_std;
  const double a = q * dt * dt * dt * dt / 4.0, b = q * dt * dt * dt / 2.0, c = q * dt * dt;
  Eigen::Matrix4d Q;
  Q << a, 0, b, 0,  //
      0, a, 0, b,   //
      b, 0, c, 0,   //
      0, b, 0, c;
  setState(track, F * stateOf(track));
  track.covariance = F * track.covariance * F.transpose() + Q;
  track.time += dt;
}

void ObstacleTracker::correctTrack(Track& track, world::Vec2 measurement, double measurement_std) {
  const Eigen::Matrix2d S = innovationCovariance(track, measurement_std);
  const Eigen::Matrix<double, 4, 2> K = track.covariance.leftCols<2>() * S.inverse();
  const Eigen::Vector2d y(measurement.x - track.position.x, measurement.y - track.position.y);
  setState(track, stateOf(track) + K * y);
  // Joseph form: stays symmetric and positive definite.
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  IKH.leftCols<2>() -= K;
  track.covariance = IKH * track.covariance * IKH.transpose() +
                     measurement_std * measurement_std * K * K.transpose();
}

double ObstacleTracker::measurementStd(const Cluster& cluster) const {
  const double std = std::hypot(config_.measurement_std, config_.spacing_noise * cluster.spacing);
  return cluster.occluded ? std::max(std, config_.occluded_std) : std;
}

double ObstacleTracker::mahalanobis(const Track& track, const Cluster& cluster) const {
  const Eigen::Vector2d y(cluster.center.x - track.position.x, cluster.center.y - track.position.y);
  return std::sqrt(y.dot(innovationCovariance(track, measurementStd(cluster)).ldlt().solve(y)));
}

std::vector<std::optional<std::size_t>> ObstacleTracker::associate(
    std::span<const Cluster> clusters) const {
  // Greedy global nearest neighbour: gated pairs, closest first.
  struct Pair {
    double distance;
    std::size_t track, cluster;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t)
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      const double d = mahalanobis(tracks_[t], clusters[c]);
      if (d <= config_.gate) pairs.push_back({d, t, c});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(a.distance, a.track, a.cluster) < std::tie(b.distance, b.track, b.cluster);
  });
  std::vector<std::optional<std::size_t>> match(tracks_.size());
  std::vector<bool> used(clusters.size(), false);
  for (const Pair& p : pairs) {
    if (match[p.track] || used[p.cluster]) continue;
    match[p.track] = p.cluster;
    used[p.cluster] = true;
  }
  return match;
}

Track ObstacleTracker::startTrack(double time, const Cluster& cluster, std::size_t index) {
  const double p0 = std::pow(measurementStd(cluster), 2);
  const double v0 = config_.initial_velocity_std * config_.initial_velocity_std;
  Track t;
  t.id = next_id_++;
  t.time = t.last_update = time;
  t.position = cluster.center;
  t.covariance.diagonal() << p0, p0, v0, v0;
  t.radius = cluster.radius;
  t.hits = 1;
  t.confirmed = config_.confirm_hits <= 1;
  t.detection = index;
  return t;
}

void ObstacleTracker::update(double time, std::span<const Cluster> clusters,
                             const std::function<bool(const Track&)>& observable) {
  if (!std::isfinite(time) || (time_ && time < *time_))
    throw core::InputError("tracker: update time " + std::to_string(time) +
                           " is before the last one (" + std::to_string(time_.value_or(0.0)) + ")");
  time_ = time;
  for (Track& t : tracks_) predictTrack(t, time - t.time, config_.acceleration_std);
  const std::vector<std::optional<std::size_t>> match = associate(clusters);
  std::vector<bool> used(clusters.size(), false);
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    track.detection = match[t];
    if (!match[t]) {
      if (!observable || observable(track)) ++track.misses;
      continue;
    }
    const Cluster& c = clusters[*match[t]];
    used[*match[t]] = true;
    correctTrack(track, c.center, measurementStd(c));
    if (!c.occluded) track.radius += config_.radius_smoothing * (c.radius - track.radius);
    ++track.hits;
    track.misses = 0;
    track.last_update = time;
    track.confirmed = track.confirmed || track.hits >= config_.confirm_hits;
  }
  std::erase_if(tracks_, [&](const Track& t) {
    return (!t.confirmed && t.misses > 0) || t.misses >= config_.max_misses ||
           time - t.last_update > config_.max_coast_time;
  });
  for (std::size_t c = 0; c < clusters.size(); ++c)
    if (!used[c]) tracks_.push_back(startTrack(time, clusters[c], c));
}

std::vector<Track> ObstacleTracker::confirmed() const {
  std::vector<Track> out;
  for (const Track& t : tracks_)
    if (t.confirmed) out.push_back(t);
  return out;
}

std::vector<Track> ObstacleTracker::predict(double time) const {
  if (!std::isfinite(time) || (time_ && time < *time_))
    throw core::InputError("tracker: cannot predict back to " + std::to_string(time) +
                           " s, before the last update");
  std::vector<Track> out = confirmed();
  for (Track& t : out) predictTrack(t, time - t.time, config_.acceleration_std);
  return out;
}

}  // namespace hybridnav::mapping
