// Warehouse generator: shelf rows with aisles and cross aisles, pallets on the floor.
#include <vector>

#include "generators_internal.hpp"

namespace hybridnav::world::detail {
namespace {

bool overlaps(const Rect& a, const Rect& b) {
  return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

}  // namespace

OccupancyGrid drawWarehouse(const WarehouseConfig& config, core::Rng& rng) {
  const double res = config.resolution;
  const int wall = toCells(config.wall_thickness, res);
  const int perimeter = toCells(config.perimeter_aisle, res);
  const int length = toCells(config.shelf_length, res), depth = toCells(config.shelf_depth, res);
  const int aisle = toCells(config.aisle_width, res);
  const int cross = toCells(config.cross_aisle_width, res);
  const int n = config.shelves_per_row, rows = config.shelf_rows;
  const int margin = wall + perimeter;
  OccupancyGrid grid(2 * margin + n * length + (n - 1) * cross,
                     2 * margin + rows * depth + (rows - 1) * aisle, res);
  addBorder(grid, wall);
  std::vector<Rect> shelves;
  for (int r = 0; r < rows; ++r) {
    for (int b = 0; b < n; ++b) {
      const int i0 = margin + b * (length + cross), j0 = margin + r * (depth + aisle);
      fillCells(grid, i0, j0, i0 + length, j0 + depth);
      shelves.push_back({{i0 * res, j0 * res}, {(i0 + length) * res, (j0 + depth) * res}});
    }
  }
  const Vec2 lo{wall * res, wall * res};
  const Vec2 hi = grid.maxCorner() - lo;
  constexpr int kPalletTries = 32;
  for (int k = 0; k < config.pallets; ++k) {
    const double side = rng.uniform(config.min_pallet_size, config.max_pallet_size);
    for (int t = 0; t < kPalletTries; ++t) {
      const Vec2 c{rng.uniform(lo.x + 0.5 * side, hi.x - 0.5 * side),
                   rng.uniform(lo.y + 0.5 * side, hi.y - 0.5 * side)};
      const Rect pallet{c - Vec2{0.5 * side, 0.5 * side}, c + Vec2{0.5 * side, 0.5 * side}};
      bool clear = true;
      for (const Rect& s : shelves) clear = clear && !overlaps(pallet, s);
      if (!clear) continue;
      fillRect(grid, pallet);
      break;
    }
  }
  return grid;
}

}  // namespace hybridnav::world::detail
