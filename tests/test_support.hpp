#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::test {

/// \brief Path inside ../shared/data. Tests that need it skip when it is absent:
/// `if (!std::filesystem::exists(p)) GTEST_SKIP() << "no shared data at " << p;`
inline std::filesystem::path sharedData(const std::string& relative) {
  return std::filesystem::path(HYBRIDNAV_SHARED_DATA) / relative;
}

/// \brief Path inside the repository's source tree.
inline std::filesystem::path sourcePath(const std::string& relative) {
  return std::filesystem::path(HYBRIDNAV_SOURCE_DIR) / relative;
}

/// \brief A free width x height grid with a one-cell occupied border.
inline std::shared_ptr<world::OccupancyGrid> walledGrid(int width, int height, double resolution) {
  auto grid = std::make_shared<world::OccupancyGrid>(width, height, resolution);
  for (int i = 0; i < width; ++i) {
    grid->set(i, 0, world::CellState::Occupied);
    grid->set(i, height - 1, world::CellState::Occupied);
  }
  for (int j = 0; j < height; ++j) {
    grid->set(0, j, world::CellState::Occupied);
    grid->set(width - 1, j, world::CellState::Occupied);
  }
  return grid;
}

/// \brief Marks column i of the grid occupied over its full height (a wall with no gap).
inline void wallAcross(world::OccupancyGrid& grid, int i) {
  for (int j = 0; j < grid.height(); ++j) grid.set(i, j, world::CellState::Occupied);
}

}  // namespace hybridnav::test
