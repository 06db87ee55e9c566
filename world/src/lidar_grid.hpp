#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::world::detail {

/// Exact 2D ray traversal of an occupancy grid that leaps over empty space.
///
/// The walk is Amanatides & Woo's ("A Fast Voxel Traversal Algorithm for Ray Tracing", 1987).
/// Empty space is skipped with a distance field computed once: for each of the four quadrants
/// of ray directions, every cell stores the side of the largest square of non-blocking cells
/// that has the cell at one corner and extends in that quadrant's directions (the classic
/// largest-empty-square recurrence). A ray heading into that quadrant cannot meet a blocking
/// cell before it leaves the square, so the walk jumps straight to the cell where it does; the
/// exit is computed from the same crossing parameters as the cell walk, and cells next to
/// blocking ones (square side 1) are walked one by one, so the result is the exact distance to
/// the first blocking cell boundary, as with a plain walk. The jump is the 2D, per-quadrant form
/// of empty-space skipping with chessboard distances (sphere tracing, Hart 1996; proximity
/// clouds, Cohen & Sheffer 1994). Cells outside the grid are free.
class GridRaycaster {
 public:
  GridRaycaster(const OccupancyGrid& grid, bool unknown_blocks);

  /// A ray origin in cell units: the grid is [0, W) x [0, H).
  struct Origin {
    double ux;
    double uy;
  };
  Origin locate(Vec2 o) const;

  /// Distance (m) from o along the unit direction (dx, dy) to the boundary of the first
  /// blocking cell (0 when o lies in one), or `limit` when none is closer than `limit`.
  double cast(Origin o, double dx, double dy, double limit) const;
  double cast(Vec2 o, double dx, double dy, double limit) const {
    return cast(locate(o), dx, dy, limit);
  }

 private:
  int width_ = 0;
  int height_ = 0;
  int stride_ = 0;  ///< row length of the padded fields: width + 2
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  Vec2 origin_{};
  /// Per quadrant (bit 0: x decreasing, bit 1: y decreasing), row-major over the grid padded
  /// by one cell on each side: square side in cells, 0 = blocking, kOutside = padding.
  std::array<std::vector<std::uint8_t>, 4> squares_;
};

}  // namespace hybridnav::world::detail
