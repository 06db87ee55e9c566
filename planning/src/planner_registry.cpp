#include "hybridnav/planning/planner_registry.hpp"

#include <algorithm>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/ompl_planner.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::planning {

std::vector<std::string> plannerNames() {
  std::vector<std::string> names = {"astar", "thetastar"};
  for (const auto& n : OmplPlanner::plannerNames()) names.push_back(n);
  return names;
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
  const auto& ompl = OmplPlanner::plannerNames();
  if (std::find(ompl.begin(), ompl.end(), name) != ompl.end()) {
    if (!grid) throw world::InputError("planner " + world::quote(name) + ": no grid given");
    OmplPlannerConfig config;
    config.planner = name;
    config.unknown_is_free = options.unknown_is_free;
    config.seed = options.seed;
    return std::make_unique<OmplPlanner>(*grid, config);
  }
  std::string valid;
  for (const auto& n : plannerNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw world::InputError("unknown planner " + world::quote(name) + " (valid planners: " + valid +
                          ")");
}

}  // namespace hybridnav::planning
