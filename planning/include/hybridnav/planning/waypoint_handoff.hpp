#pragma once

#include <cstddef>
#include <vector>

#include "hybridnav/world/geometry.hpp"

namespace hybridnav::planning {

/// \brief How a global path becomes waypoints for a local controller.
struct WaypointConfig {
  double spacing = 1.0;        ///< distance between consecutive waypoints along the path (m)
  double switch_radius = 0.6;  ///< a waypoint closer than this to the robot counts as reached (m)
  void validate() const;
};

/// \brief Hands the waypoints of a global path to a local controller one at a time.
///
/// The path is resampled at `spacing` (the final goal always kept, headings along the path).
/// update(pose) answers which waypoint to track now: it projects the robot onto the path
/// (searching forward from the last projection, so it never goes backwards), skips
/// waypoints the projection has passed, and switches when the current one is within the
/// switch radius. The last waypoint is never skipped.
class WaypointHandoff {
 public:
  WaypointHandoff() = default;
  WaypointHandoff(const std::vector<world::Pose2D>& path, WaypointConfig config = {});

  /// \brief Advances with the robot's pose; returns the index of the waypoint to track.
  std::size_t update(const world::Pose2D& robot);
  const std::vector<world::Pose2D>& waypoints() const { return waypoints_; }
  std::size_t currentIndex() const { return current_; }
  const world::Pose2D& current() const { return waypoints_.at(current_); }
  /// \brief The waypoint after the current one (the current one when it is the last).
  const world::Pose2D& next() const {
    return waypoints_.at(current_ + 1 < waypoints_.size() ? current_ + 1 : current_);
  }
  bool atLast() const { return current_ + 1 >= waypoints_.size(); }
  bool empty() const { return waypoints_.empty(); }
  /// \brief Arc length (m) along the resampled path of the robot's last projection.
  double progress() const { return progress_; }
  double pathLength() const { return arc_.empty() ? 0.0 : arc_.back(); }
  /// \brief Distance from a point to the path polyline (m).
  double distanceToPath(world::Vec2 p) const;

 private:
  std::vector<world::Pose2D> waypoints_;
  std::vector<double> arc_;  // arc length of each waypoint along the path (m)
  WaypointConfig config_{};
  std::size_t current_ = 0;
  std::size_t segment_ = 0;  // segment of the last projection
  double progress_ = 0.0;
};

}  // namespace hybridnav::planning
