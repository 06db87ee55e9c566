#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/npy.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/robot.hpp"
#include "hybridnav/world/scene.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world {

/// \brief Geometry and protocol constants of BARN (Perille et al., "Benchmarking Metric Ground
/// Navigation", SSRR 2020) and of the BARN challenge's run.py (metres, radians, seconds).
struct BarnConstants {
  static constexpr int kGridSize = 30;              ///< rows and columns of the obstacle grid
  static constexpr double kCellSize = 0.15;         ///< cylinder spacing (m)
  static constexpr double kCylinderRadius = 0.075;  ///< (m)
  static constexpr double kCylinderX0 = -4.425;     ///< x of the cylinder of row 0 (m)
  static constexpr double kCylinderY0 = 5.175;      ///< y of the cylinder of column 0 (m)
  static constexpr double kPathX0 = -4.575;         ///< run.py path mapping: x = 0.15 r + this
  static constexpr double kPathY0 = 5.075;          ///< run.py path mapping: y = 0.15 c + this
  static constexpr double kStartX = -2.25;          ///< (m)
  static constexpr double kStartY = 3.0;            ///< (m)
  static constexpr double kStartYaw = 1.57;         ///< (rad), as in run.py
  static constexpr double kGoalOffsetY = 10.0;      ///< goal = start + (0, 10) (m)
  static constexpr double kGoalTolerance = 1.0;     ///< success radius (m)
  static constexpr double kTimeLimit = 100.0;       ///< episode limit (s)
  static constexpr double kSideWallYMin = 0.225;    ///< first side-wall cylinder (m)
  static constexpr double kSideWallYMax = 5.025;    ///< last side-wall cylinder (m)
  static constexpr double kBackWallY = 0.075;       ///< back-wall cylinder row (m)
};

/// \brief One BARN world: the 30 x 30 obstacle grid, the reference path and the challenge task.
///
/// Axis mapping: BARN row r runs along x and column c along y. `grid` is the BARN grid as an
/// OccupancyGrid with cell (i, j) = (r, c), resolution 0.15 m, placed so that each cell centre
/// is its cylinder centre (x = -4.425 + 0.15 r, y = 5.175 + 0.15 c).
struct BarnWorld {
  int index = 0;
  OccupancyGrid grid;
  std::vector<CellIndex> path;       ///< reference path cells (i = r, j = c); first one repeated
  std::vector<Vec2> reference_path;  ///< start, path mapped as in run.py, goal (m)
  Pose2D start{};
  Pose2D goal{};
  double reference_length = 0.0;  ///< run.py's L: length of reference_path (m)
  std::vector<Circle> cylinders;  ///< one per obstacle cell of the grid, rows 0 and 29 included
  /// \brief The two side walls and the back wall that close the start area (y < 5.1 m), as
  /// boxes enclosing their rows of touching cylinders (conservative by at most 0.075 m in the
  /// cusps between cylinders).
  std::vector<Box> walls;
};

/// \brief Options of the BARN scene built from a BarnWorld.
struct BarnSceneConfig {
  double resolution = 0.05;  ///< rasterised grid cell size (m)
  double side_margin = 1.5;  ///< free space beside the walls, x outside [-4.5, 0] (m)
  double goal_margin = 1.5;  ///< free space beyond the goal, y up to goal.y + this (m)
  /// \brief Clearpath Jackal (0.508 x 0.430 m) as a circle of radius 0.25 m: between its
  /// inscribed (0.215 m) and circumscribed (0.333 m) radii; limits are the library defaults.
  RobotSpec robot{Footprint{Footprint::Kind::Circle, 0.25}, DiffDriveLimits{}};
  /// \brief Throws InputError naming the field on a non-positive or non-finite value.
  void validate() const;
};

/// \brief Loads world `index` from a BARN folder: grid_files/grid_N.npy (int (30, 30), 1 =
/// obstacle) and path_files/path_N.npy (int (K, 2) cells). Throws InputError naming the file
/// on a missing file, wrong shape, non-binary grid value or path cell outside the grid.
BarnWorld loadBarnWorld(const std::filesystem::path& barn_dir, int index);

/// \brief loadBarnWorld from the grid and path arrays; the sources name them in messages.
BarnWorld barnWorldFromArrays(const NpyArray& grid, const NpyArray& path, int index,
                              const std::string& grid_source, const std::string& path_source);

/// \brief A bare BARN grid_N.npy as the 30 x 30 grid of BarnWorld::grid (same placement).
OccupancyGrid loadBarnGrid(const std::filesystem::path& npy_path);

/// \brief The true world of a BARN task: cylinders and walls in `shapes` (exact geometry for
/// collision) and rasterised into `grid` (a cell is occupied when a shape overlaps it), start,
/// goal, tolerance 1 m, time limit 100 s and the reference length L.
///
/// The grid covers x in [-4.5 - side_margin, side_margin], y in [0, goal.y + goal_margin];
/// beyond the obstacle field (y > 9.6 m) the world is open, as in Gazebo.
Scene barnScene(const BarnWorld& world, const BarnSceneConfig& config = {});

/// \brief Number of worlds in the BARN dataset (indices 0..299).
inline constexpr int kBarnWorlds = 300;

/// \brief BARN world indices from "test" (index % 6 == 0: 0, 6, ..., 294), "train" (the other
/// 250), "all" (0..299) or a list "N,M,..." with ranges "A-B", sorted and unique. Throws
/// InputError naming `field` on anything else or an index above 299.
std::vector<int> parseBarnWorlds(std::string_view spec, std::string_view field = "worlds");

/// \brief loadBarnWorld followed by barnScene.
Scene loadBarnScene(const std::filesystem::path& barn_dir, int index,
                    const BarnSceneConfig& config = {});

}  // namespace hybridnav::world
