#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "hybridnav/planning/global_planner.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::planning {

/// \brief Search algorithm of a GridPlanner.
enum class GridAlgorithm {
  AStar,      ///< exact 8-connected A*, octile moves, no corner cutting
  ThetaStar,  ///< any-angle Theta* (Nash et al. 2007) over the same cells
};

/// \brief Settings of a GridPlanner.
struct GridPlannerConfig {
  GridAlgorithm algorithm = GridAlgorithm::AStar;
  bool unknown_is_free = false;  ///< whether unknown cells may be crossed
  void validate() const {}
};

/// \brief A cell path and its length in cells (1 straight, sqrt 2 diagonal).
struct CellPath {
  std::vector<world::CellIndex> cells;
  double length_cells = 0.0;
};

/// \brief Heuristic graph search on an occupancy grid: A* and Theta*.
///
/// Moves follow the MovingAI benchmark rules (Sturtevant 2012): 8-connected, cost 1
/// straight and sqrt(2) diagonal, a diagonal move only when both orthogonal neighbours are
/// passable. A* returns optimal octile paths, the source of reference lengths; Theta* relaxes
/// parents along lines of sight and returns shorter any-angle paths. Cells are blocked when
/// occupied (or unknown, unless unknown_is_free) or closer than the requested robot radius
/// plus margin to an occupied cell (an inflation computed per radius and cached).
class GridPlanner final : public GlobalPlanner {
 public:
  explicit GridPlanner(std::shared_ptr<const world::OccupancyGrid> grid,
                       GridPlannerConfig config = {});
  ~GridPlanner() override;

  PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                  const PlanRequest& request) override;
  std::string name() const override;
  /// \brief Replaces the grid (same size and origin); clears the cached inflations.
  bool updateMap(const world::OccupancyGrid& belief) override;

  /// \brief Search between two cells with the given inflation radius (m); nullopt when no
  /// path exists or either cell is blocked.
  std::optional<CellPath> searchCells(world::CellIndex start, world::CellIndex goal,
                                      double inflation_m = 0.0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hybridnav::planning
