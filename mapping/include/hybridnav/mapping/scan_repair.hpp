#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "hybridnav/mapping/tracking.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

/// \brief Replaces damaged beams (reading exactly 0) by the ranges the map predicts.
///
/// Each dead beam is cast through `map` from the sensor pose (robot pose with the spec's
/// mount) with an exact cell walk (Amanatides & Woo 1987): the range is the distance to the
/// first occupied cell, clamped to [min_range, max_range]; unknown cells and the space
/// outside the map let the beam through (the LiDAR's convention). Live beams are left alone.
/// Returns how many beams were filled. This is how the hybrid lets its map stand in for a broken
/// sensor sector: with the known map, or the belief built so far while driving.
std::size_t fillDeadBeams(const world::OccupancyGrid& map, const world::Pose2D& robot_pose,
                          const world::LidarSpec& spec, std::span<float> ranges);

/// \brief As fillDeadBeams above, and each dead beam also meets the discs of `tracks` (their
/// radius) at the positions predicted for `time` (s): the nearer of map and track wins, so a
/// tracked person inside a dead sector stays visible. A beam starting inside a disc reads
/// min_range, as the LiDAR does.
std::size_t fillDeadBeams(const world::OccupancyGrid& map, std::span<const Track> tracks,
                          double time, const world::Pose2D& robot_pose,
                          const world::LidarSpec& spec, std::span<float> ranges);

/// \brief The range along one ray through the map (m), as fillDeadBeams casts it.
double castGridRay(const world::OccupancyGrid& map, world::Vec2 origin, double angle,
                   double max_range);

/// \brief What the robot's own scans have shown so far, to fill its dead beams without a map.
///
/// A grid over a fixed window in which the end point of every live beam short of max_range
/// (nudged half a cell into the obstacle) is marked occupied; fill() casts the dead beams of
/// a later scan through it (fillDeadBeams). Obstacles never seen read as max_range. Static
/// worlds only: nothing is ever cleared except by clear().
class ScanMemory {
 public:
  /// \brief An empty memory over the window of `extent` (its size, resolution and origin).
  explicit ScanMemory(const world::OccupancyGrid& extent);
  void clear();
  void insert(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
              std::span<const float> ranges);
  std::size_t fill(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                   std::span<float> ranges) const {
    return fillDeadBeams(grid_, robot_pose, spec, ranges);
  }
  const world::OccupancyGrid& grid() const { return grid_; }

 private:
  world::OccupancyGrid grid_;
  std::vector<world::CellIndex> marked_;  // cells set occupied, for a cheap clear()
};

}  // namespace hybridnav::mapping
