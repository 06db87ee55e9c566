#include "hybridnav/planning/planner_registry.hpp"

#include <algorithm>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/ompl_planner.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::planning {
namespace {

constexpr std::string_view kGuided = "+guided";
constexpr std::string_view kTube = "+tube";

bool endsWith(const std::string& s, std::string_view tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool isOmpl(const std::string& name) {
  const auto& ompl = OmplPlanner::plannerNames();
  return std::find(ompl.begin(), ompl.end(), name) != ompl.end();
}

bool isGuidable(const std::string& name) {
  const auto& g = guidedPlannerBases();
  return std::find(g.begin(), g.end(), name) != g.end();
}

}  // namespace

const std::vector<std::string>& guidedPlannerBases() {
  static const std::vector<std::string> names = {
      "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar", "ABITstar", "AITstar", "PRMstar"};
  return names;
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> names = {"astar", "thetastar"};
  for (const auto& n : OmplPlanner::plannerNames()) names.push_back(n);
  for (const auto& n : guidedPlannerBases()) names.push_back(n + std::string(kGuided));
  for (const auto& n : guidedPlannerBases()) names.push_back(n + std::string(kTube));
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
  OmplPlannerConfig config;
  config.planner = name;
  for (const std::string_view tail : {kGuided, kTube}) {
    if (!endsWith(name, tail)) continue;
    const std::string base = name.substr(0, name.size() - tail.size());
    if (!isGuidable(base)) break;
    config.planner = base;
    config.guidance.enabled = true;
    config.guidance.seed_solution = tail == kGuided;
  }
  if (isOmpl(config.planner)) {
    if (!grid) throw world::InputError("planner " + world::quote(name) + ": no grid given");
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
