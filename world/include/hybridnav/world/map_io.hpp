#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {

/// \brief ROS map_server map (yaml + pgm). Modes trinary (default), scale, raw; negate;
/// origin [x, y, yaw] of the lower-left pixel; image path relative to the yaml's folder.
/// Image row 0 is the top: it becomes grid row height - 1. Throws InputError naming the file
/// and field on malformed input.
OccupancyGrid loadMapServer(const std::filesystem::path& yaml_path);
/// \brief loadMapServer from the YAML text and the image's bytes (the YAML's `image` field is
/// checked but not read); `yaml_path` names the YAML in messages.
OccupancyGrid parseMapServer(std::string_view yaml_text, std::string_view image_bytes,
                             const std::filesystem::path& yaml_path);

/// \brief MovingAI `.map` (octile): `.` and `G` free, everything else occupied.
/// Resolution 1 m/cell, origin (0, 0); file row 0 (top) becomes grid row height - 1, so
/// MovingAI (x, y) maps to cell (x, height - 1 - y). CRLF tolerant.
OccupancyGrid loadMovingAiMap(const std::filesystem::path& path);

/// \brief One line of a MovingAI `.scen` file (coordinates in the file's own convention:
/// x = column, y = row from the top).
struct MovingAiScenario {
  int bucket = 0;
  std::string map;
  int width = 0;
  int height = 0;
  int start_x = 0;
  int start_y = 0;
  int goal_x = 0;
  int goal_y = 0;
  double optimal_length = 0.0;
};
std::vector<MovingAiScenario> loadMovingAiScen(const std::filesystem::path& path);
/// \brief loadMovingAiMap and loadMovingAiScen from a file's text; `source` names it.
OccupancyGrid parseMovingAiMap(std::string_view text, const std::string& source);
std::vector<MovingAiScenario> parseMovingAiScen(std::string_view text, const std::string& source);

/// \brief The two files of a map_server map.
struct MapServerFiles {
  std::filesystem::path yaml;
  std::filesystem::path pgm;
};

/// \brief The two files a map_server map under `prefix` consists of: `prefix`.yaml, `prefix`.pgm.
MapServerFiles mapServerFiles(const std::filesystem::path& prefix);

/// \brief Writes `grid` as a map_server map, `prefix`.pgm and `prefix`.yaml, the way ROS's
/// map_saver writes them: trinary (free 254, occupied 0, unknown 205), the YAML naming the
/// image by file name, negate 0, occupied_thresh 0.65, free_thresh 0.196; each file written
/// atomically, the image first. loadMapServer() reads every cell back in its class.
MapServerFiles saveMapServer(const OccupancyGrid& grid, const std::filesystem::path& prefix);
/// \brief The PGM (P5, maxval 255, top row first) and YAML texts saveMapServer() writes.
std::string mapServerPgm(const OccupancyGrid& grid);
std::string mapServerYaml(const OccupancyGrid& grid, const std::string& image);

/// \brief Any supported bare map by extension: `.yaml`/`.yml` (map_server), `.map`
/// (MovingAI), `.npy` (BARN grid).
OccupancyGrid loadMap(const std::filesystem::path& path);

}  // namespace hybridnav::world
