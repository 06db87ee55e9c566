#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hybridnav/planning/global_planner.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::planning {

/// \brief The global planner `navigate`, the examples and the demo use unless told otherwise:
/// RRT-Connect guided by an A* search (README "Global planners under navigation"); "thetastar" is
/// the grid planner.
inline constexpr const char* kDefaultPlanner = "RRTConnect+guided";

/// \brief Settings shared by every planner the registry builds.
struct PlannerOptions {
  bool unknown_is_free = false;  ///< whether unknown cells may be crossed
  std::uint32_t seed = 1;        ///< seed of sampling-based planners
  void validate() const {}
};

/// \brief A planner by name: "astar", "thetastar", an OMPL planner name, or a guided OMPL
/// configuration (GuidanceConfig): "<Planner>+guided" (grid search, tube sampling and the grid
/// path as a first solution) or "<Planner>+tube" (tube sampling only), for the planners of
/// guidedPlannerBases(). Throws InputError listing the valid names on an unknown one.
std::unique_ptr<GlobalPlanner> makePlanner(const std::string& name,
                                           std::shared_ptr<const world::OccupancyGrid> grid,
                                           const PlannerOptions& options = {});

/// \brief Every name makePlanner accepts: grid planners, OMPL's, then the guided configurations.
std::vector<std::string> plannerNames();

/// \brief The OMPL planners with "+guided" and "+tube" configurations.
const std::vector<std::string>& guidedPlannerBases();

}  // namespace hybridnav::planning
