#pragma once

#include <cstdint>
#include <vector>

#include "hybridnav/mapping/distance_map.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::planning::detail {

/// Exact clearance of points to the blocked cells (as squares) of a grid.
///
/// The DistanceMap's centre-to-centre distances give a lower bound at any point; the exact
/// distance to the blocked squares nearby is computed only where that bound does not decide.
class ClearanceField {
 public:
  ClearanceField(const world::OccupancyGrid& grid, bool unknown_is_free, double max_distance);

  /// Whether `grid` has this field's size, resolution and origin.
  bool sameGeometry(const world::OccupancyGrid& grid) const;
  /// Re-reads a grid of the same geometry; distances change only near changed cells.
  void update(const world::OccupancyGrid& grid);

  bool inBounds(world::Vec2 p) const;
  bool blocked(int i, int j) const {
    return blocked_[static_cast<std::size_t>(j) * width_ + static_cast<std::size_t>(i)] != 0;
  }
  /// Exact distance from p to the nearest blocked square, at most cap; 0 outside the grid or in a
  /// blocked cell.
  double exact(world::Vec2 p, double cap) const;
  /// A lower bound of exact(p, inf), from the distance map alone.
  double lowerBound(world::Vec2 p) const;
  /// The distance map's interpolated estimate (smooth, not exact).
  double estimate(world::Vec2 p) const { return distance_.clearance(p); }

  /// p inside the grid, outside blocked cells, with exact clearance >= required.
  bool valid(world::Vec2 p, double required) const;
  /// A radius s >= min_step such that every point within s of p is valid except for a shortfall
  /// of at most min_step / 2 between p and s; negative when p itself is invalid.
  double safeStep(world::Vec2 p, double required, double min_step) const;
  /// Every point of segment a-b valid, up to a shortfall of min_step / 2 between checks.
  bool segmentValid(world::Vec2 a, world::Vec2 b, double required, double min_step,
                    double max_step) const;

  /// Whether start and goal cells are joined by 8-connected cells that may hold a valid point;
  /// false proves that no valid path exists.
  bool mayConnect(world::Vec2 start, world::Vec2 goal, double required) const;

  double resolution() const { return resolution_; }
  world::Vec2 origin() const { return origin_; }
  world::Vec2 maxCorner() const {
    return {origin_.x + width_ * resolution_, origin_.y + height_ * resolution_};
  }
  int width() const { return width_; }
  int height() const { return height_; }
  double maxDistance() const { return max_distance_; }

 private:
  bool isBlocked(world::CellState s) const {
    return s == world::CellState::Occupied || (!unknown_is_free_ && s == world::CellState::Unknown);
  }

  bool unknown_is_free_ = false;
  double max_distance_ = 5.0;
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  world::Vec2 origin_{};
  std::vector<std::uint8_t> blocked_;
  mapping::DistanceMap distance_;
};

}  // namespace hybridnav::planning::detail
