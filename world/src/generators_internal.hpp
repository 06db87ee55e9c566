// Building blocks shared by the scene generators (private to hybridnav_world).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/world/agents.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world::detail {

// ---- Rasterisation: a cell takes the state when its centre lies inside the shape. ----
void fillRect(OccupancyGrid& grid, const Rect& rect, CellState state = CellState::Occupied);
void fillDisc(OccupancyGrid& grid, Vec2 center, double radius,
              CellState state = CellState::Occupied);
void fillBox(OccupancyGrid& grid, const Box& box, CellState state = CellState::Occupied);
/// Sets every cell of the half-open cell range [i0, i1) x [j0, j1), clipped to the grid.
void fillCells(OccupancyGrid& grid, int i0, int j0, int i1, int j1,
               CellState state = CellState::Occupied);
/// Occupies a frame `cells` wide along the grid's outer edge.
void addBorder(OccupancyGrid& grid, int cells);
/// A length in metres as a whole number of cells (nearest, at least `at_least`).
int toCells(double metres, double resolution, int at_least = 1);

// ---- Traversability. ----
/// Labels of the 4-connected components of the Free cells of `traversable` (row-major,
/// -1 for blocked cells).
std::vector<int> labelComponents(const OccupancyGrid& traversable);

// ---- Start, goal and agents. ----
struct Placement {
  Pose2D start;
  Pose2D goal;
  std::vector<AgentSpec> agents;
};

/// Samples start, goal and agents on `grid`; nullopt when this draw admits none.
std::optional<Placement> place(const OccupancyGrid& grid, const PlacementConfig& config,
                               double robot_radius, core::Rng& rng);

/// Throws InputError when `width_m` cannot pass a robot of `robot_radius` with the margin.
void requirePassable(double width_m, std::string_view field, double robot_radius,
                     const PlacementConfig& placement);

/// Child stream seeds: draw k of seed s uses Rng(attemptSeeds(s, n)[k]).
std::vector<std::uint64_t> attemptSeeds(std::uint64_t seed, int attempts);

Scene assembleScene(std::string name, OccupancyGrid grid, Placement placement,
                    const RobotSpec& robot, const LidarSpec& lidar);

[[noreturn]] void throwNoDraw(std::string_view generator, std::uint64_t seed, int attempts);

// ---- The map draws; each fills a fresh grid from `rng`. ----
OccupancyGrid drawRandomObstacles(const RandomObstaclesConfig& config, core::Rng& rng);
OccupancyGrid drawMaze(const MazeConfig& config, core::Rng& rng);
OccupancyGrid drawWarehouse(const WarehouseConfig& config, core::Rng& rng);
OccupancyGrid drawCave(const CaveConfig& config, core::Rng& rng);

}  // namespace hybridnav::world::detail
