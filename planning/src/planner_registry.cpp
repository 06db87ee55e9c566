#include "hybridnav/planning/planner_registry.hpp"

#include <algorithm>
#include <mutex>
#include <utility>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/ompl_planner.hpp"

namespace hybridnav::planning {
namespace {

struct Entry {
  std::string name;
  PlannerFactory factory;
  PlannerTraits traits;
};

/// The built-in planners, then the registered ones; guarded by `mutex`.
struct Registry {
  std::mutex mutex;
  std::vector<Entry> entries;
  Registry() {
    for (const auto algorithm : {GridAlgorithm::AStar, GridAlgorithm::ThetaStar}) {
      const bool astar = algorithm == GridAlgorithm::AStar;
      entries.push_back({astar ? "astar" : "thetastar",
                         [algorithm](std::shared_ptr<const world::OccupancyGrid> grid,
                                     const PlannerOptions& options) {
                           GridPlannerConfig c;
                           c.algorithm = algorithm;
                           c.unknown_is_free = options.unknown_is_free;
                           return std::make_unique<GridPlanner>(std::move(grid), c);
                         },
                         {true, astar ? "grid A*, 8-connected" : "grid Theta*, any-angle"}});
    }
    // OMPL draws every RNG seed from one process-wide generator.
    for (const auto& name : OmplPlanner::plannerNames())
      entries.push_back(
          {name,
           [name](std::shared_ptr<const world::OccupancyGrid> grid, const PlannerOptions& options) {
             OmplPlannerConfig c;
             c.planner = name;
             c.unknown_is_free = options.unknown_is_free;
             c.seed = options.seed;
             return std::make_unique<OmplPlanner>(*grid, c);
           },
           {false, "OMPL " + name}});
    // Guided configurations: "+guided" (grid search, tube sampling, the grid path as a first
    // solution) and "+tube" (tube sampling only), serialised like every OMPL planner.
    for (const bool seed_solution : {true, false})
      for (const auto& base : guidedPlannerBases())
        entries.push_back({base + (seed_solution ? "+guided" : "+tube"),
                           [base, seed_solution](std::shared_ptr<const world::OccupancyGrid> grid,
                                                 const PlannerOptions& options) {
                             OmplPlannerConfig c;
                             c.planner = base;
                             c.unknown_is_free = options.unknown_is_free;
                             c.seed = options.seed;
                             c.guidance.enabled = true;
                             c.guidance.seed_solution = seed_solution;
                             return std::make_unique<OmplPlanner>(*grid, c);
                           },
                           {false, "OMPL " + base +
                                       (seed_solution ? " guided by A* (tube, first solution)"
                                                      : " sampling in an A* tube")}});
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

/// Runs the wrapped planner's queries one at a time across the process (recursive: a serialised
/// planner may plan with another one inside its own query).
class SerializedPlanner final : public GlobalPlanner {
 public:
  explicit SerializedPlanner(std::unique_ptr<GlobalPlanner> inner) : inner_(std::move(inner)) {}
  PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                  const PlanRequest& request) override {
    const std::lock_guard lock(mutex());
    return inner_->plan(start, goal, request);
  }
  std::string name() const override { return inner_->name(); }
  bool updateMap(const world::OccupancyGrid& belief) override { return inner_->updateMap(belief); }

 private:
  static std::recursive_mutex& mutex() {
    static std::recursive_mutex m;
    return m;
  }
  std::unique_ptr<GlobalPlanner> inner_;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

Entry find(const std::string& name) {
  Registry& r = registry();
  std::vector<std::string> names;
  {
    const std::lock_guard lock(r.mutex);
    for (const Entry& e : r.entries)
      if (e.name == name) return e;
    for (const Entry& e : r.entries) names.push_back(e.name);
  }
  throw core::InputError("unknown planner " + core::quote(name) +
                         " (valid planners: " + joined(names) + ")");
}

}  // namespace

const std::vector<std::string>& guidedPlannerBases() {
  static const std::vector<std::string> names = {
      "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar", "ABITstar", "AITstar", "PRMstar"};
  return names;
}

void registerPlanner(const std::string& name, PlannerFactory factory, PlannerTraits traits) {
  if (name.empty() || name.find_first_of(", \t\n") != std::string::npos)
    throw core::InputError(
        "registerPlanner: the name must be non-empty without commas or "
        "spaces, got " +
        core::quote(name));
  if (!factory) throw core::InputError("registerPlanner: no factory for " + core::quote(name));
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  for (Entry& e : r.entries)
    if (e.name == name) {
      e.factory = std::move(factory);
      e.traits = std::move(traits);
      return;
    }
  r.entries.push_back({name, std::move(factory), std::move(traits)});
}

std::vector<std::string> plannerNames() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const Entry& e : r.entries) names.push_back(e.name);
  return names;
}

bool hasPlanner(const std::string& name) {
  const auto names = plannerNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

PlannerTraits plannerTraits(const std::string& name) {
  return find(name).traits;
}

std::unique_ptr<GlobalPlanner> makePlanner(const std::string& name,
                                           std::shared_ptr<const world::OccupancyGrid> grid,
                                           const PlannerOptions& options) {
  options.validate();
  const Entry entry = find(name);
  if (!grid) throw core::InputError("planner " + core::quote(name) + ": no grid given");
  std::unique_ptr<GlobalPlanner> planner = entry.factory(std::move(grid), options);
  if (!planner)
    throw core::InputError("planner " + core::quote(name) + ": its factory returned nothing");
  if (!entry.traits.concurrent) return std::make_unique<SerializedPlanner>(std::move(planner));
  return planner;
}

}  // namespace hybridnav::planning
