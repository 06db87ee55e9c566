#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hybridnav/planning/global_planner.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::planning {

/// \brief The global planner `navigate`, the examples and the demo use unless told otherwise:
/// RRT-Connect guided by an A* search (docs/results.md, "Global planners under navigation");
/// "thetastar" is the grid planner.
inline constexpr const char* kDefaultPlanner = "RRTConnect+guided";

/// \brief Settings shared by every planner the registry builds.
struct PlannerOptions {
  bool unknown_is_free = false;  ///< whether unknown cells may be crossed
  std::uint32_t seed = 1;        ///< seed of sampling-based planners
  void validate() const {}
};

/// \brief Builds a planner over `grid` (never null when called by the registry) with the shared
/// options; throws InputError when the grid or the options do not suit it.
using PlannerFactory = std::function<std::unique_ptr<GlobalPlanner>(
    std::shared_ptr<const world::OccupancyGrid> grid, const PlannerOptions& options)>;

/// \brief What callers that run many queries need to know about a registered planner.
struct PlannerTraits {
  /// \brief Queries of separate instances may run on several threads at once, each giving
  /// what it gives alone. False for planners that draw from process-wide state (OMPL's seed
  /// generator is one per process): makePlanner then returns the planner behind a process-wide
  /// lock, so that its queries run one at a time and stay reproducible.
  bool concurrent = true;
  std::string summary;  ///< one line for listings ("grid A*", "OMPL RRTConnect", ...)
};

/// \brief Adds a planner under `name`, or replaces the one of that name, so that makePlanner,
/// plannerNames() and through them `hybridnav plan`, `plan-bench`, `navigate` and the studies
/// reach it exactly like a built-in one. Thread-safe; register before starting runs that
/// use it. Throws InputError on an empty name, a name with a comma or space (the command line
/// lists planners comma separated), or an empty factory.
void registerPlanner(const std::string& name, PlannerFactory factory, PlannerTraits traits = {});

/// \brief A planner by name: "astar", "thetastar", an OMPL planner name, a guided OMPL
/// configuration (GuidanceConfig): "<Planner>+guided" (grid search, tube sampling and the grid
/// path as a first solution) or "<Planner>+tube" (tube sampling only) for the planners of
/// guidedPlannerBases(), or a registered one.
/// Throws InputError listing the valid names on an unknown one, or when `grid` is null.
std::unique_ptr<GlobalPlanner> makePlanner(const std::string& name,
                                           std::shared_ptr<const world::OccupancyGrid> grid,
                                           const PlannerOptions& options = {});

/// \brief Every name makePlanner accepts: grid planners first, then OMPL's, the guided
/// configurations, then the registered ones in registration order.
std::vector<std::string> plannerNames();

/// \brief Whether `name` is a planner makePlanner accepts.
bool hasPlanner(const std::string& name);

/// \brief The traits of a planner; InputError (listing the valid names) on an unknown one.
PlannerTraits plannerTraits(const std::string& name);

/// \brief The OMPL planners with "+guided" and "+tube" configurations.
const std::vector<std::string>& guidedPlannerBases();

}  // namespace hybridnav::planning
