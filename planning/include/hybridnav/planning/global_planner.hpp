#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::planning {

/// \brief Outcome of a planning query. Expected failures are values, not exceptions.
enum class PlanStatus {
  Exact,          ///< a path that reaches the goal
  Approximate,    ///< a path that ends near, not at, the goal
  StartOccupied,  ///< the start is in collision for the robot radius
  GoalOccupied,   ///< the goal is in collision for the robot radius
  OutOfBounds,    ///< start or goal outside the map
  NoPath,         ///< the search finished without connecting start and goal
  Timeout,        ///< the work budget (PlanRequest::iterations) ran out before a path was found
  Cancelled,      ///< the cancel callback asked to stop
  /// The wall-clock cap (PlanRequest::time_limit) ran out before the work budget: the result
  /// (a path found so far, or none) depends on the machine's speed and load, not on the seed.
  TimeCap,
};

/// \brief Lower-case name of a status ("exact", "no_path", ...).
std::string_view toString(PlanStatus status);

/// \brief What a planning query asks for.
///
/// A query's result is fixed by its inputs, the planner's seed and the work budget
/// (`iterations`); `time_limit` is only an outer wall-clock cap. A query that hits the cap
/// reports PlanStatus::TimeCap instead of silently returning a different path.
struct PlanRequest {
  double time_limit = 1.0;        ///< wall-clock cap (s)
  double robot_radius = 0.0;      ///< radius of the disc the path must keep free (m)
  double clearance_margin = 0.0;  ///< extra free distance beyond the radius (m)
  std::function<bool()> cancel;   ///< polled during the search; true stops it
  /// Work budget of a sampling planner: evaluations of its termination condition (about one
  /// per iteration); 0 = the planner's default for this time limit (about half of it on a
  /// busy reference machine; a fixed number, so still reproducible). Grid searches are
  /// bounded by the grid.
  std::uint64_t iterations = 0;
  /// \brief Throws InputError on a negative or non-finite value, a zero time limit, or a value
  /// beyond the limits of planning/limits.hpp.
  void validate() const;
};

/// \brief A planned path and how it was found.
struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::vector<world::Pose2D> path;  ///< start ... goal; headings where the space has them
  double cost = 0.0;                ///< path length (m) unless the planner says otherwise
  double solve_time_s = 0.0;        ///< wall-clock time spent (s)

  /// \brief A path to drive: exact, approximate, or the path a capped query had found.
  bool solved() const {
    return status == PlanStatus::Exact || status == PlanStatus::Approximate ||
           (status == PlanStatus::TimeCap && !path.empty());
  }
};

/// \brief Length of a polyline through the path's positions (m).
double pathLength(const std::vector<world::Pose2D>& path);

/// \brief A global strategy: start and goal in, a path out.
///
/// The single method a user implements to put their own strategy in front of a local
/// controller. Configure in the constructor; plan() may be called many times.
class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  virtual PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                          const PlanRequest& request) = 0;
  /// \brief A short name for tables ("astar", "RRTConnect", ...).
  virtual std::string name() const = 0;
  /// \brief Takes a new belief grid (same size and origin), for navigation in a map that is
  /// built while driving. Planners that cannot follow a changing map return false.
  virtual bool updateMap(const world::OccupancyGrid& belief) {
    (void)belief;
    return false;
  }
};

}  // namespace hybridnav::planning
