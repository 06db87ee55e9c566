#include "hybridnav/world/map_io.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/barn.hpp"

namespace hybridnav::world {

OccupancyGrid loadMap(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") return loadMapServer(path);
  if (ext == ".map") return loadMovingAiMap(path);
  if (ext == ".npy") return loadBarnGrid(path);
  throw core::InputError(path.string() + ": unknown map extension '" + ext +
                         "' (supported: .yaml, .yml (ROS map_server), .map (MovingAI), .npy (BARN "
                         "grid))");
}

}  // namespace hybridnav::world
