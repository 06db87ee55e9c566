#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::planning {

/// \brief Settings of frontier exploration.
struct ExplorationConfig {
  NavigatorConfig navigator{};          ///< legs drive with this (map_mode is set to Unknown)
  std::size_t min_frontier_cells = 20;  ///< smaller frontiers are ignored (sensor speckle)
  double goal_clearance_margin = 0.3;   ///< a frontier goal keeps radius + this from obstacles (m)
  double approach_radius = 1.0;         ///< a goal lies at most this far from its frontier (m)
  double seen_radius = 0.3;      ///< a leg stops once no unknown cell is this close to its target
  double leg_time_limit = 20.0;  ///< a leg's budget: this plus twice the route at v_max (s)
  double revisit_radius = 0.5;   ///< targets this close to an earlier one are not chosen again (m)
  int max_goals = 200;
  void validate() const;
};

/// \brief One frontier goal and how its leg ended.
struct ExplorationLeg {
  world::Vec2 goal{};              ///< where the robot was sent
  world::Vec2 target{};            ///< the frontier cell it was sent to look at
  std::size_t frontier_cells = 0;  ///< size of the frontier it was chosen from
  double path_distance = 0.0;      ///< length of the known-free route to it when chosen (m)
  LegOutcome outcome = LegOutcome::Reached;
  double end_time = 0.0;  ///< simulated time at the end of the leg (s)
};

/// \brief What an exploration run produced.
struct ExplorationResult {
  NavigationResult navigation;               ///< trajectory, counters, final belief grid
  std::optional<mapping::OccupancyMap> map;  ///< the OctoMap belief (save() writes the .bt)
  std::vector<ExplorationLeg> legs;
  /// \brief Stopped because no reachable frontier was left; false when it stopped early or
  /// the frontiers left are ones a leg failed to reach.
  bool complete = false;
  double explored_fraction = 0.0;  ///< of the true free space (see exploredFraction)
};

/// \brief Fraction of the true free space the belief knows as free: true free cells
/// 8-connected to `start` whose belief state is Free, over all those cells. Both grids
/// share one window (the belief is built over the scene's grid).
double exploredFraction(const world::OccupancyGrid& belief, const world::OccupancyGrid& truth,
                        world::Vec2 start);

/// \brief Frontier exploration (Yamauchi 1997) of the simulator's scene, its map unknown.
///
/// The belief is built from the LiDAR while driving. Each leg goes to the nearest frontier
/// by a route through known free space wide enough for the robot (a wavefront over the
/// belief): the goal is the cell with room for the robot nearest the frontier's most central
/// cell (the target), within approach_radius and in sight of it. Where no frontier offers
/// such a goal, a bare 5 cm beyond the radius is room enough, and then the frontier's cell
/// nearest by route is the target. The leg ends when the
/// target's surroundings have been seen, when the goal is reached, or when its time budget
/// runs out. Exploration ends when no reachable frontier is left (complete), after max_goals, or
/// when the episode ends (the scene's time limit, or a contact in EndEpisode mode).
ExplorationResult explore(GlobalPlanner& planner, LocalController& controller,
                          world::Simulator& sim, ExplorationConfig config, std::uint64_t seed);

}  // namespace hybridnav::planning
