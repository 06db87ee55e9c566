#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

/// \brief An inclusive rectangle of grid cells: columns i0..i1, rows j0..j1.
struct CellBox {
  int i0 = 0, j0 = 0, i1 = -1, j1 = -1;
};

/// \brief Settings of the robot's occupancy belief.
struct OccupancyMapConfig {
  double resolution = 0.05;         ///< voxel edge (m)
  double prob_hit = 0.7;            ///< occupancy probability of a beam end (OctoMap's default)
  double prob_miss = 0.4;           ///< occupancy probability along a beam
  double clamp_min = 0.1192;        ///< lower clamping probability
  double clamp_max = 0.971;         ///< upper clamping probability
  double occupied_threshold = 0.5;  ///< probability above which a voxel is occupied
  void validate() const;
};

/// \brief The robot's belief about the world: an `octomap::OcTree` holding one thin z slab.
///
/// Voxels live in the world frame (metres) at z = resolution / 2, so a saved `.bt` opens in
/// any OctoMap tool. Space never observed is unknown; whether the planner treats it as free
/// or blocked is the planner's choice. A belief is built either from a known grid or online
/// from LiDAR scans at known poses (free-space clearing along each beam; beams at max range
/// clear but do not mark; beams reading 0, a damaged sensor, are ignored).
class OccupancyMap {
 public:
  /// \brief An empty (all unknown) belief over the window of `extent` (its cells, origin).
  OccupancyMap(const world::OccupancyGrid& extent, OccupancyMapConfig config = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap& other);

  /// \brief A belief equal to a known grid: occupied and free cells certain, unknown absent.
  static OccupancyMap fromGrid(const world::OccupancyGrid& grid);

  /// \brief Integrates one scan taken from the robot pose (the spec's mount applied).
  void insertScan(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                  std::span<const float> ranges);

  /// \brief Free, occupied or unknown at a world point.
  world::CellState state(world::Vec2 p) const;
  /// \brief Projects the belief onto its window as a 2D grid (a copy).
  world::OccupancyGrid toGrid() const;
  /// \brief The projection itself, kept up to date by insertScan (valid while the map lives).
  const world::OccupancyGrid& grid() const;
  /// \brief The cells whose state changed since the last call (nullopt: none), then forgets them.
  std::optional<CellBox> takeChanges();
  /// \brief Counts of the window's cells by state.
  world::CellCounts counts() const;
  /// \brief Incremented whenever a scan changes the state of any cell (cheap change test).
  std::uint64_t version() const { return version_; }
  double resolution() const;

  /// \brief Writes the tree as OctoMap binary `.bt`, unpruned (writeBinaryConst), atomically.
  void save(const std::filesystem::path& path) const;
  /// \brief Reads a `.bt` file written by save() or another OctoMap tool; the window is the
  /// tree's bounding box. Throws InputError on a missing, truncated or foreign file.
  static OccupancyMap load(const std::filesystem::path& path);
  /// \brief load() from the bytes of a `.bt` file; `source` names it in messages.
  ///
  /// OctoMap's reader trusts its input (it recurses once per level of the stream and reads
  /// past a lying header), so the bytes are checked first: the header (`id OcTree`, a node
  /// count below 2^32, a finite resolution in [1e-4, 1000] m), then the node stream, walked
  /// without recursion: at most 16 levels, exactly the declared number of nodes, no inner
  /// node without children, no bytes after the tree. The tree's extent in the slab's plane
  /// may cover at most kMaxWindowCells cells. Any violation is an InputError naming `source`.
  static OccupancyMap fromBinary(std::string_view bytes, const std::string& source);
  /// \brief Largest window (cells) a loaded tree may span: 4096 x 4096.
  static constexpr std::int64_t kMaxWindowCells = std::int64_t{1} << 24;
  /// \brief Number of leaf voxels in the tree.
  std::size_t leafCount() const;

 private:
  OccupancyMap() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t version_ = 0;
};

}  // namespace hybridnav::mapping
