#pragma once

#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

/// \brief Settings of a DistanceMap.
struct DistanceMapConfig {
  bool unknown_is_occupied = false;  ///< whether unknown cells count as obstacles
  double max_distance = 5.0;         ///< distances are capped here (m); bounds update windows
  void validate() const;
};

/// \brief Clearance to the nearest obstacle for any point of a 2D grid.
///
/// An exact Euclidean distance transform between cell centres (Felzenszwalb & Huttenlocher,
/// "Distance Transforms of Sampled Functions", 2012): two 1D lower-envelope passes, O(cells).
/// clearance(p) interpolates the centre distances bilinearly and subtracts half a cell, a
/// close estimate of the distance from p to the nearest occupied cell's edge (exact for
/// points on a cell centre facing a wall along an axis). Points outside the grid have zero
/// clearance. update() recomputes only the window that a change can influence.
class DistanceMap {
 public:
  DistanceMap() = default;
  explicit DistanceMap(const world::OccupancyGrid& grid, DistanceMapConfig config = {});

  /// \brief Clearance at a world point (m); 0 inside obstacles and outside the grid.
  double clearance(world::Vec2 p) const;
  /// \brief Distance from cell (i, j)'s centre to the nearest obstacle cell centre (m),
  /// capped at max_distance; 0 on obstacle cells.
  double cellDistance(int i, int j) const {
    return distance_[static_cast<std::size_t>(j) * width_ + static_cast<std::size_t>(i)];
  }
  /// \brief Re-reads `grid` (same size) and recomputes the distances near the cells whose
  /// obstacle state changed. Returns the number of changed cells.
  std::size_t update(const world::OccupancyGrid& grid);
  /// \brief As update(grid), comparing only the cells of columns i0..i1 and rows j0..j1 (the
  /// caller knows nothing changed elsewhere).
  std::size_t update(const world::OccupancyGrid& grid, int i0, int j0, int i1, int j1);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void recompute(int i0, int j0, int i1, int j1);
  bool isObstacle(world::CellState s) const {
    return s == world::CellState::Occupied ||
           (config_.unknown_is_occupied && s == world::CellState::Unknown);
  }

  DistanceMapConfig config_{};
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  world::Vec2 origin_{};
  std::vector<std::uint8_t> obstacle_;
  std::vector<float> distance_;  // metres, row-major
};

}  // namespace hybridnav::mapping
