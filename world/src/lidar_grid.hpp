#pragma once

#include <cstdint>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::world::detail {

/// Exact 2D ray traversal of an occupancy grid (Amanatides & Woo 1987). Cells outside the grid
/// are free.
class GridRaycaster {
 public:
  GridRaycaster(const OccupancyGrid& grid, bool unknown_blocks);

  /// Distance (m) from o along the unit direction (dx, dy) to the boundary of the first
  /// blocking cell (0 when o lies in one), or `limit` when none is closer than `limit`.
  double cast(Vec2 o, double dx, double dy, double limit) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  Vec2 origin_{};
  std::vector<std::uint8_t> blocked_;  ///< row-major, 1 = blocks beams
};

}  // namespace hybridnav::world::detail
