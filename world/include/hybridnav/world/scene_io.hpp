#pragma once

/// The hybridnav scene file (YAML). One file is one navigation task:
///
/// ```yaml
/// name: office_01                      # optional; default: the file's stem
/// map: {file: maps/x.yaml}             # map_server yaml, MovingAI .map or BARN grid .npy,
///                                      # relative to this file's folder (see loadMap)
/// # ... or, instead of map:
/// generator: {type: office, seed: 7, width: 20, height: 14, resolution: 0.05}
/// robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0,
///         alpha_max: 2.0}              # or footprint: rectangle with length and width
/// lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0, mount: [0, 0, 0]}
/// start: [x, y, yaw]                   # yaw optional (0); required with map:
/// goal: [x, y, yaw]
/// goal_tolerance: 0.3                  # optional (m)
/// time_limit: 100                      # optional (s)
/// reference_length: 12.3               # optional (m)
/// shapes:
///   - {type: circle, center: [x, y], radius: r}
///   - {type: box, center: [x, y], size: [w, h], yaw: 0}
/// agents:
///   - {type: constant_velocity, position: [x, y], velocity: [vx, vy], radius: 0.25}
///   - {type: patrol, waypoints: [[x, y], [x, y]], speed: 0.8, radius: 0.25}
///   - {type: pedestrian, position: [x, y], speed: 1.0, radius: 0.25}
/// ```
///
/// Units are metres, seconds and radians; the one exception is the LiDAR's `fov_deg`.
/// Every block except map/generator is optional and defaults to the C++ struct defaults
/// (RobotSpec, LidarSpec, Scene, AgentSpec). `generator:` takes `type` (random, maze, office,
/// warehouse, cave), `seed`, and any field of that generator's config struct
/// (generators.hpp) by its C++ name, including the PlacementConfig fields (flat, e.g.
/// `min_start_goal_distance`, `pedestrians`, `start_yaw: toward_goal | random`). The robot
/// and LiDAR of the file are those the generator draws for. start, goal, shapes and agents
/// given next to a generator replace what the generator produced.
///
/// Unknown keys, wrong types, non-finite numbers, missing required fields and a start, goal
/// or agent outside the map are InputErrors naming the file, the line and the field.
/// Occupied start or goal cells are not errors (planners report them as statuses).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>

#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {

/// \brief The grid comes from a map file (as the caller names it: absolute, or relative to
/// the working directory).
struct MapFileSource {
  std::filesystem::path file;
};

/// \brief The grid is regenerated from a generator config and seed.
struct GeneratorSource {
  GeneratorConfig config;
  std::uint64_t seed = 0;
};

/// \brief Where a scene file's grid comes from; the grid itself is never written.
using MapSource = std::variant<MapFileSource, GeneratorSource>;

/// \brief A scene together with the source of its grid.
struct LoadedScene {
  Scene scene;
  MapSource map;
};

/// \brief Reads a scene file. Throws InputError naming the file, line and field.
Scene loadScene(const std::filesystem::path& yaml);

/// \brief loadScene, also returning where the grid came from (to edit and save it again).
LoadedScene loadSceneFile(const std::filesystem::path& yaml);

/// \brief A scene file, or a bare map (map_server yaml with an `image:` key, MovingAI .map,
/// BARN .npy) loaded with loadMap.
std::variant<Scene, OccupancyGrid> loadSceneOrMap(const std::filesystem::path& path);

/// \brief Parses scene YAML text; `origin` names it in messages and is the base of relative
/// map paths (its folder).
LoadedScene parseScene(std::string_view yaml_text, const std::filesystem::path& origin);

/// \brief The YAML text of a scene; map file paths are written relative to `yaml`'s folder.
/// Start, goal, shapes and agents are always written out, so loading the text gives back
/// the same scene even when the grid comes from a generator.
std::string formatScene(const Scene& scene, const MapSource& map,
                        const std::filesystem::path& yaml);

/// \brief Writes formatScene(scene, map, yaml) atomically (writeFileAtomic).
void saveScene(const Scene& scene, const std::filesystem::path& yaml, const MapSource& map);

}  // namespace hybridnav::world
