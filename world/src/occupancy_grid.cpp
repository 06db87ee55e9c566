#include "hybridnav/world/occupancy_grid.hpp"

#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"

namespace hybridnav::world {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, Vec2 origin, CellState fill)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (width <= 0 || height <= 0)
    throw core::InputError("grid size must be positive, got " + std::to_string(width) + " x " +
                           std::to_string(height));
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (cells > kMaxGridCells)
    throw core::InputError("grid of " + std::to_string(width) + " x " + std::to_string(height) +
                           " cells exceeds the limit of " + std::to_string(kMaxGridCells) +
                           " cells");
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw core::InputError("grid resolution must be positive and finite, got " +
                           std::to_string(resolution));
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y))
    throw core::InputError("grid origin must be finite");
  cells_.assign(cells, fill);
}

CellIndex OccupancyGrid::cellAtUnchecked(Vec2 p) const {
  return {static_cast<int>(std::floor((p.x - origin_.x) / resolution_)),
          static_cast<int>(std::floor((p.y - origin_.y) / resolution_))};
}

std::optional<CellIndex> OccupancyGrid::cellAt(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  const CellIndex c = cellAtUnchecked(p);
  if (!inBounds(c)) return std::nullopt;
  return c;
}

CellCounts OccupancyGrid::counts() const {
  CellCounts n;
  for (CellState s : cells_) {
    switch (s) {
      case CellState::Free:
        ++n.free;
        break;
      case CellState::Occupied:
        ++n.occupied;
        break;
      case CellState::Unknown:
        ++n.unknown;
        break;
    }
  }
  return n;
}

}  // namespace hybridnav::world
