#include "hybridnav/planning/planner_registry.hpp"

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::planning {

std::vector<std::string> plannerNames() {
  return {"astar", "thetastar"};
}

std::unique_ptr<GlobalPlanner> makePlanner(const std::string& name,
                                           std::shared_ptr<const world::OccupancyGrid> grid,
                                           const PlannerOptions& options) {
  options.validate();
  GridPlannerConfig grid_config;
  grid_config.unknown_is_free = options.unknown_is_free;
  if (name == "astar" || name == "thetastar") {
    grid_config.algorithm = name == "astar" ? GridAlgorithm::AStar : GridAlgorithm::ThetaStar;
    return std::make_unique<GridPlanner>(std::move(grid), grid_config);
  }
  std::string valid;
  for (const auto& n : plannerNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw world::InputError("unknown planner '" + name + "' (valid planners: " + valid + ")");
}

}  // namespace hybridnav::planning
