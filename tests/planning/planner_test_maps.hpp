#pragma once

// Maps and an exact, planner-independent geometry check for the planning tests.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::test {

/// 40 x 40 cells of 0.1 m (4 m x 4 m), all free.
inline world::OccupancyGrid openMap() {
  return world::OccupancyGrid(40, 40, 0.1);
}

/// The open map with a wall over columns 19-20 (x in [1.9, 2.1]) and, when gap_cells > 0, an
/// opening of gap_cells rows centred on y = 2.05 (rows 20 - gap/2 ... ).
inline world::OccupancyGrid wallMap(int gap_cells) {
  world::OccupancyGrid g = openMap();
  const int first = 20 - gap_cells / 2;
  for (int j = 0; j < g.height(); ++j) {
    if (gap_cells > 0 && j >= first && j < first + gap_cells) continue;
    g.set(19, j, world::CellState::Occupied);
    g.set(20, j, world::CellState::Occupied);
  }
  return g;
}

/// The open map with `boxes` random rectangles of 2-5 cells a side.
inline world::OccupancyGrid clutteredMap(std::uint64_t seed, int boxes = 14) {
  world::OccupancyGrid g = openMap();
  core::Rng rng(seed);
  for (int b = 0; b < boxes; ++b) {
    const int w = rng.uniformInt(2, 5), h = rng.uniformInt(2, 5);
    const int i0 = rng.uniformInt(0, g.width() - w), j0 = rng.uniformInt(0, g.height() - h);
    for (int j = j0; j < j0 + h; ++j)
      for (int i = i0; i < i0 + w; ++i) g.set(i, j, world::CellState::Occupied);
  }
  return g;
}

/// Exact distance from p to the square of cell (i, j).
inline double distanceToCell(const world::OccupancyGrid& g, world::Vec2 p, int i, int j) {
  const double r = g.resolution();
  const double x0 = g.origin().x + i * r, y0 = g.origin().y + j * r;
  const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + r)});
  const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + r)});
  return std::hypot(dx, dy);
}

/// Smallest exact distance from any point of the polyline (sampled every 0.002 cells) to any
/// non-free cell square, by brute force over all cells; -1 when a sample leaves the map.
inline double pathClearance(const world::OccupancyGrid& g, const std::vector<world::Pose2D>& path) {
  std::vector<world::CellIndex> blocked;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      if (!g.isFree(i, j)) blocked.push_back({i, j});
  const double step = 0.002 * g.resolution();
  double best = std::numeric_limits<double>::infinity();
  auto visit = [&](world::Vec2 p) {
    if (!g.cellAt(p)) {
      best = -1.0;
      return;
    }
    for (const auto& c : blocked) best = std::min(best, distanceToCell(g, p, c.i, c.j));
  };
  for (std::size_t k = 0; k < path.size() && best >= 0.0; ++k) {
    if (k == 0) {
      visit(path[0].position());
      continue;
    }
    const world::Vec2 a = path[k - 1].position(), b = path[k].position();
    const int n = std::max(1, static_cast<int>(std::ceil(world::distance(a, b) / step)));
    for (int m = 1; m <= n && best >= 0.0; ++m) visit(a + (static_cast<double>(m) / n) * (b - a));
  }
  return best;
}

}  // namespace hybridnav::test
