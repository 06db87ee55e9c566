// ROS map_server maps out: PREFIX.pgm and PREFIX.yaml as map_saver writes them.
//
// map_saver's trinary output (map_server's map_saver.cpp, the defaults of nav2's
// map_saver_cli): free cells 254, occupied 0, unknown 205; the YAML names the image by its
// file name, negate 0, occupied_thresh 0.65 and free_thresh 0.196. Read back with those
// thresholds, 254 is p = 0.004 (free), 0 is p = 1 (occupied) and 205 is p = 0.19608, just
// above free_thresh and below occupied_thresh (unknown), so every cell keeps its class.
#include <charconv>
#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/map_io.hpp"

namespace hybridnav::world {
namespace {

/// Shortest text that reads back as the same double.
std::string exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

unsigned char sample(CellState s) {
  switch (s) {
    case CellState::Free:
      return 254;
    case CellState::Occupied:
      return 0;
    case CellState::Unknown:
      break;
  }
  return 205;
}

}  // namespace

std::string mapServerPgm(const OccupancyGrid& grid) {
  std::string pgm = "P5\n# CREATOR: hybridnav " + exact(grid.resolution()) + " m/pix\n" +
                    std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + static_cast<std::size_t>(grid.width()) * grid.height());
  std::size_t k = header;
  for (int j = grid.height() - 1; j >= 0; --j)  // image row 0 is the top
    for (int i = 0; i < grid.width(); ++i) pgm[k++] = static_cast<char>(sample(grid.at(i, j)));
  return pgm;
}

std::string mapServerYaml(const OccupancyGrid& grid, const std::string& image) {
  return "image: " + image + "\nresolution: " + exact(grid.resolution()) + "\norigin: [" +
         exact(grid.origin().x) + ", " + exact(grid.origin().y) +
         ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

MapServerFiles mapServerFiles(const std::filesystem::path& prefix) {
  MapServerFiles files{prefix, prefix};
  files.yaml += ".yaml";
  files.pgm += ".pgm";
  return files;
}

MapServerFiles saveMapServer(const OccupancyGrid& grid, const std::filesystem::path& prefix) {
  if (prefix.filename().empty())
    throw core::InputError(prefix.string() + ": map prefix names a folder, not a file name");
  const MapServerFiles files = mapServerFiles(prefix);
  // The image first: a YAML on disk always names an image that is complete.
  core::writeFileAtomic(files.pgm, mapServerPgm(grid));
  core::writeFileAtomic(files.yaml, mapServerYaml(grid, files.pgm.filename().string()));
  return files;
}

}  // namespace hybridnav::world
