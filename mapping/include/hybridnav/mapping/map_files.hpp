#pragma once

#include <filesystem>
#include <variant>

#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::mapping {

/// \brief Any bare map file as a grid: an OctoMap `.bt` (a belief such as `explore --out`
/// writes, projected onto the tree's bounding box: occupied, free, never observed = unknown),
/// or anything world::loadMap reads (map_server yaml, MovingAI .map, BARN .npy).
world::OccupancyGrid loadMapFile(const std::filesystem::path& path);

/// \brief world::loadSceneOrMap, with `.bt` files read as bare maps too.
std::variant<world::Scene, world::OccupancyGrid> loadSceneOrMapFile(
    const std::filesystem::path& path);

/// \brief `prior` resampled onto the window of `window` (its size, resolution and origin):
/// each cell takes the prior's state at the cell's centre, unknown where the prior does not
/// reach. Lets a map saved by one run (whose window may be the belief's bounding box) be the
/// starting belief of another over a scene's grid.
world::OccupancyGrid resampleOnto(const world::OccupancyGrid& prior,
                                  const world::OccupancyGrid& window);

}  // namespace hybridnav::mapping
