#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "hybridnav/world/geometry.hpp"

namespace hybridnav::world {

/// \brief State of one grid cell.
enum class CellState : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

/// \brief Integer cell index: i = column (x), j = row (y), counted from the lower-left origin.
struct CellIndex {
  int i = 0;
  int j = 0;
  friend bool operator==(CellIndex, CellIndex) = default;
};

/// \brief Cell counts of a grid by state.
struct CellCounts {
  std::size_t free = 0;
  std::size_t occupied = 0;
  std::size_t unknown = 0;
};

/// \brief A 2D occupancy grid in the world frame.
///
/// Cell (i, j) covers [origin.x + i r, origin.x + (i + 1) r) x [origin.y + j r, ...), with
/// i = column and j = row counted from the lower-left corner. Loaders convert from each file
/// format's convention (image row 0 at the top, MovingAI y down, BARN rows) to this one.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// \brief A width x height grid (cells), all `fill`, resolution in m/cell, origin = lower-left
  /// corner of cell (0, 0) in metres. Throws InputError on a non-positive size or resolution,
  /// or more than kMaxGridCells cells (limits.hpp).
  OccupancyGrid(int width, int height, double resolution, Vec2 origin = {},
                CellState fill = CellState::Free);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  Vec2 origin() const { return origin_; }
  /// \brief World-frame extent: the upper-right corner (metres).
  Vec2 maxCorner() const {
    return {origin_.x + width_ * resolution_, origin_.y + height_ * resolution_};
  }

  bool inBounds(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  bool inBounds(CellIndex c) const { return inBounds(c.i, c.j); }
  /// \brief State of cell (i, j); cells outside the grid read as `outside`.
  CellState at(int i, int j, CellState outside = CellState::Occupied) const {
    return inBounds(i, j) ? cells_[index(i, j)] : outside;
  }
  CellState at(CellIndex c) const { return at(c.i, c.j); }
  void set(int i, int j, CellState s) { cells_[index(i, j)] = s; }
  void set(CellIndex c, CellState s) { set(c.i, c.j, s); }
  bool isOccupied(int i, int j) const { return at(i, j) == CellState::Occupied; }
  bool isFree(int i, int j) const { return at(i, j) == CellState::Free; }

  /// \brief The cell containing world point p, if inside the grid.
  std::optional<CellIndex> cellAt(Vec2 p) const;
  /// \brief The cell containing p, without a bounds check (may be outside).
  CellIndex cellAtUnchecked(Vec2 p) const;
  /// \brief Centre of cell (i, j) in world coordinates (metres).
  Vec2 cellCenter(int i, int j) const {
    return {origin_.x + (i + 0.5) * resolution_, origin_.y + (j + 0.5) * resolution_};
  }
  Vec2 cellCenter(CellIndex c) const { return cellCenter(c.i, c.j); }

  CellCounts counts() const;
  /// \brief Row-major cell storage, index = j * width + i.
  const std::vector<CellState>& cells() const { return cells_; }
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(i);
  }

  friend bool operator==(const OccupancyGrid&, const OccupancyGrid&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Vec2 origin_{};
  std::vector<CellState> cells_;
};

}  // namespace hybridnav::world
