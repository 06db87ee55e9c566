#pragma once

// The `hybridnav sim-bench` measurement: the simulated LiDAR against OctoMap's raycaster.

#include <cstdint>

#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

/// \brief Throughput of the simulated lidar, optionally against OctoMap's raycaster.
struct LidarBenchResult {
  double scans_per_s = 0.0;          ///< world::Lidar::scan rate on one thread (scans/s)
  double octomap_scans_per_s = 0.0;  ///< octomap::OcTree::castRay rate (scans/s), 0 if skipped
  double mean_range_m = 0.0;         ///< mean range over all Lidar beams (m)
  int beams = 0;                     ///< beams per scan
  double ratio = 0.0;                ///< scans_per_s / octomap_scans_per_s, 0 if skipped
};

/// \brief Times `scans` Lidar scans from random free poses (seeded) on `grid`, and, when
/// `with_octomap`, the same scans through octomap::OcTree::castRay on a one-voxel-thick OcTree
/// built from the blocking cells at the grid resolution.
LidarBenchResult benchLidar(const world::OccupancyGrid& grid, const world::LidarSpec& spec,
                            int scans, std::uint64_t seed, bool with_octomap);

/// \brief The benchmark map: 20 x 20 m at 0.05 m (400 x 400 cells), border walls and about 30
/// random rectangles and discs rasterised by cell centre; the same seed gives the same map.
world::OccupancyGrid makeBenchMap(std::uint64_t seed);

}  // namespace hybridnav::mapping
