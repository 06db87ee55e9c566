#pragma once

#include <cstddef>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

/// \brief A connected group of frontier cells: free cells next to unknown space.
struct Frontier {
  std::vector<world::CellIndex> cells;
  world::Vec2 centroid{};  ///< mean of the cell centres (m)
  std::size_t size() const { return cells.size(); }
};

/// \brief Frontiers of a belief grid (Yamauchi 1997): free cells with a 4-neighbour unknown
/// cell, grouped by 8-connectivity; groups smaller than min_cells are dropped. Largest first.
std::vector<Frontier> findFrontiers(const world::OccupancyGrid& belief, std::size_t min_cells = 5);

}  // namespace hybridnav::mapping
