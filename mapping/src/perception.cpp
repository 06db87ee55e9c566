// One robot's perception step: classify against the map, cluster, track.
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/tracking.hpp"

namespace hybridnav::mapping {

void PerceptionConfig::validate() const {
  classifier.validate();
  clustering.validate();
  tracker.validate();
  if (!(moving_speed >= 0.0) || !std::isfinite(moving_speed))
    throw core::InputError("perception.moving_speed must be >= 0, got " +
                           std::to_string(moving_speed));
}

Perception::Perception(const world::OccupancyGrid& map, PerceptionConfig config)
    : config_((config.validate(), config)),
      classifier_(map, config_.classifier),
      tracker_(config_.tracker) {}

void Perception::reset() {
  tracker_.reset();
  classes_.clear();
  clusters_.clear();
  confirmed_.clear();
}

void Perception::update(double time, const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                        std::span<const float> ranges) {
  classes_.resize(ranges.size());
  classifier_.classify(robot_pose, spec, ranges, classes_);
  clusters_ = clusterReturns(robot_pose, spec, ranges, classes_, config_.clustering);
  spec_ = spec;
  const world::Vec2 o = robot_pose.transform(spec.mount.position());
  sensor_ = {o.x, o.y, robot_pose.theta + spec.mount.theta};
  tracker_.update(time, clusters_, [&](const Track& t) { return observable(t, ranges); });
  confirmed_ = tracker_.confirmed();
}

bool Perception::observable(const Track& track, std::span<const float> ranges) const {
  const world::Vec2 rel = sensor_.inverseTransform(track.position);
  const double d = rel.norm();
  if (d <= track.radius) return true;  // around the sensor: it cannot be missed
  if (d - track.radius >= spec_.max_range) return false;
  // The beam nearest the bearing of the track's centre.
  const double inc = spec_.angleIncrement();
  const double offset = world::wrapAngle(std::atan2(rel.y, rel.x)) - spec_.angleMin();
  long k = inc > 0.0 ? std::lround(offset / inc) : 0;
  if (spec_.fov >= 2.0 * world::kPi - 1e-9) {
    k = ((k % spec_.beams) + spec_.beams) % spec_.beams;
  } else if (k < 0 || k >= spec_.beams) {
    return false;  // outside the field of view
  }
  const float r = ranges[static_cast<std::size_t>(k)];
  if (r == 0.0f) return false;  // a dead beam
  // A return well short of the track: something nearer hides it.
  return r >= d - track.radius - config_.clustering.max_gap;
}

std::size_t Perception::maskMovingReturns(std::span<float> ranges) const {
  if (ranges.size() != classes_.size())
    throw core::InputError("maskMovingReturns: " + std::to_string(ranges.size()) +
                           " ranges for a scan of " + std::to_string(classes_.size()) + " beams");
  std::size_t masked = 0;
  const int n = static_cast<int>(ranges.size());
  for (const Track& t : tracker_.tracks()) {
    if (!t.detection || (t.confirmed && t.speed() < config_.moving_speed)) continue;
    const Cluster& c = clusters_[*t.detection];
    const int count = (c.last_beam - c.first_beam + n) % n + 1;
    for (int s = 0; s < count; ++s) {
      const auto k = static_cast<std::size_t>((c.first_beam + s) % n);
      if (classes_[k] != ReturnClass::Dynamic || ranges[k] == 0.0f) continue;
      ranges[k] = 0.0f;
      ++masked;
    }
  }
  return masked;
}

}  // namespace hybridnav::mapping
