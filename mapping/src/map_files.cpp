// Bare map files of every kind, OctoMap `.bt` included, and priors resampled onto a window.
#include "hybridnav/mapping/map_files.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/scene_io.hpp"

namespace hybridnav::mapping {
namespace {

std::string extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool isOctoMap(const std::filesystem::path& path) {
  return extension(path) == ".bt";
}

}  // namespace

world::OccupancyGrid loadMapFile(const std::filesystem::path& path) {
  if (isOctoMap(path)) return OccupancyMap::load(path).toGrid();
  const std::string ext = extension(path);
  if (ext != ".yaml" && ext != ".yml" && ext != ".map" && ext != ".npy")
    throw core::InputError(path.string() + ": unknown map extension '" + ext +
                           "' (supported: .yaml, .yml (ROS map_server), .map (MovingAI), .npy "
                           "(BARN grid), .bt (OctoMap))");
  return world::loadMap(path);
}

std::variant<world::Scene, world::OccupancyGrid> loadSceneOrMapFile(
    const std::filesystem::path& path) {
  const std::string ext = extension(path);
  if (ext != ".yaml" && ext != ".yml") return loadMapFile(path);  // every bare-map format
  return world::loadSceneOrMap(path);
}

world::OccupancyGrid resampleOnto(const world::OccupancyGrid& prior,
                                  const world::OccupancyGrid& window) {
  world::OccupancyGrid out(window.width(), window.height(), window.resolution(), window.origin(),
                           world::CellState::Unknown);
  for (int j = 0; j < out.height(); ++j)
    for (int i = 0; i < out.width(); ++i) {
      const std::optional<world::CellIndex> c = prior.cellAt(out.cellCenter(i, j));
      if (c) out.set(i, j, prior.at(*c));
    }
  return out;
}

}  // namespace hybridnav::mapping
