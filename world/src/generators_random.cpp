// Random obstacles generator: boxes and circles scattered in a walled rectangle.
#include "generators_internal.hpp"

namespace hybridnav::world::detail {

OccupancyGrid drawRandomObstacles(const RandomObstaclesConfig& config, core::Rng& rng) {
  const double res = config.resolution;
  OccupancyGrid grid(toCells(config.width, res), toCells(config.height, res), res);
  const int border = toCells(config.wall_thickness, res);
  addBorder(grid, border);
  const Vec2 lo{border * res, border * res};
  const Vec2 hi = grid.maxCorner() - lo;
  for (int k = 0; k < config.boxes; ++k) {
    Box box;
    box.half_extents = {0.5 * rng.uniform(config.min_size, config.max_size),
                        0.5 * rng.uniform(config.min_size, config.max_size)};
    box.center = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    box.yaw = config.rotate_boxes ? wrapAngle(rng.uniform(-kPi, kPi)) : 0.0;
    fillBox(grid, box);
  }
  for (int k = 0; k < config.circles; ++k) {
    const double radius = 0.5 * rng.uniform(config.min_size, config.max_size);
    const Vec2 center{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    fillDisc(grid, center, radius);
  }
  return grid;
}

}  // namespace hybridnav::world::detail
