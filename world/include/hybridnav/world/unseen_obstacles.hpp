#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world {

struct Scene;

/// \brief Obstacles the map does not hold: discs and boxes put on or beside the route from
/// start to goal in the true world only (Scene::shapes), so that a robot planning on the
/// scene's grid meets them with its LiDAR alone. A scene option (`unseen_obstacles:` in the
/// scene YAML); every run draws its own from the run's seed.
struct UnseenObstaclesConfig {
  int count = 3;              ///< obstacles to place (fewer when the route has no room)
  double min_size = 0.3;      ///< disc diameter or box side, drawn uniformly (m)
  double max_size = 0.6;      ///< (m)
  double box_fraction = 0.5;  ///< share of boxes; the rest are discs
  double max_offset = 0.3;    ///< centre at most this far beside the route (m)
  double keep_out = 1.5;      ///< no obstacle within this distance of start or goal (m)
  /// \brief Throws InputError naming the field (scene file `where`) on a value out of range.
  void validate(const std::string& where = "unseen_obstacles") const;
};

/// \brief Most unseen obstacles a scene may ask for.
inline constexpr int kMaxUnseenObstacles = 1000;

/// \brief The obstacles of one run: placed along the shortest 4-connected route of the disc of
/// the robot's bounding radius on the scene's grid (with its shapes), each one kept only when
/// start and goal stay connected for that disc around everything placed so far, never within
/// keep_out of start or goal, never overlapping the robot at the start. Deterministic in seed.
std::vector<Shape> placeUnseenObstacles(const Scene& scene, const UnseenObstaclesConfig& config,
                                        std::uint64_t seed);

/// \brief `grid` with every cell a shape overlaps set Occupied (the cell's square, conservative
/// by half a cell's diagonal for boxes).
OccupancyGrid withShapes(const OccupancyGrid& grid, const std::vector<Shape>& shapes);

}  // namespace hybridnav::world
