#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/planning/global_planner.hpp"
#include "hybridnav/planning/ompl_guidance.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {
class OccupancyMap;
}

namespace hybridnav::planning {

/// \brief Configuration space an OmplPlanner searches.
enum class StateSpaceKind {
  R2,          ///< position only; headings follow the path
  SE2,         ///< position and free heading (a robot that turns in place)
  ReedsShepp,  ///< forward and reverse arcs of a minimum turning radius (Reeds & Shepp 1990)
  Dubins,      ///< forward-only arcs of a minimum turning radius (Dubins 1957)
};

/// \brief What an OmplPlanner's optimising planners minimise.
enum class ObjectiveKind {
  PathLength,           ///< length of the path (m)
  PathLengthClearance,  ///< length plus clearance_weight times the integral of 1 / (clearance +
                        ///< cell)
};

/// \brief Lower-case names ("r2", "se2", "reedsshepp", "dubins"; "length", "length_clearance").
std::string_view toString(StateSpaceKind kind);
std::string_view toString(ObjectiveKind kind);

/// \brief Settings of an OmplPlanner. Lengths in metres unless a field says cells.
struct OmplPlannerConfig {
  std::string planner = "RRTConnect";         ///< OMPL planner by name, one of plannerNames()
  StateSpaceKind space = StateSpaceKind::R2;  ///< configuration space
  double turning_radius = 0.5;                ///< minimum turning radius, Dubins / Reeds-Shepp (m)
  ObjectiveKind objective = ObjectiveKind::PathLength;  ///< optimisation objective
  double clearance_weight = 0.1;  ///< w (m) in cost = length + w * integral ds / (clearance + cell)
  bool unknown_is_free = false;   ///< whether unknown cells may be crossed
  double collision_check_resolution =
      0.0;                 ///< longest step between checks along a motion (m); 0 = half a cell
  double range = 0.0;      ///< extension range (m); 0 = 15 cells, or OMPL's extent / 5 if shorter
  std::uint32_t seed = 1;  ///< seed of the sampling; the k-th plan() of a planner is reproducible
  bool allow_approximate = false;  ///< report paths that end short of the goal as Approximate
  bool simplify = true;  ///< OMPL PathSimplifier: vertex reduction, shortcuts, B-spline smoothing
  bool smooth = true;    ///< NLopt smoothing of the waypoint positions (R2 and SE2 only)
  double smooth_spacing_cells =
      2.0;  ///< vertex spacing of the path handed to the optimiser (cells)
  double smooth_curvature_weight = 0.01;    ///< weight (m^2) of the squared-curvature integral
  double smooth_clearance_weight = 1000.0;  ///< weight (1/m) of the squared clearance shortfall
  double smooth_clearance_buffer_cells =
      0.25;  ///< clearance the optimiser keeps beyond radius + margin (cells)
  double smooth_max_length_increase =
      0.01;  ///< smoothed path kept only if length <= (1 + this) * simplified
  int smooth_max_evaluations = 1000;  ///< objective evaluations of the optimiser
  double curve_spacing =
      0.0;  ///< spacing of output poses along Dubins / Reeds-Shepp curves (m); 0 = one cell
  double max_clearance = 5.0;  ///< clearance is computed exactly up to here, then capped (m)
  GuidanceConfig guidance{};   ///< heuristic-search guidance (off by default)
  void validate() const;
};

/// \brief What the last plan() did on its way to the result (diagnostics, benchmarks, tests).
struct OmplPlanStats {
  std::string ompl_status;         ///< OMPL's PlannerStatus as text ("Exact solution", ...)
  std::size_t raw_vertices = 0;    ///< vertices of the planner's own path
  double raw_length = 0.0;         ///< length of the planner's own path (m)
  double simplified_length = 0.0;  ///< after simplification (= raw_length when simplify is off) (m)
  double smoothed_length = 0.0;    ///< optimiser's path, accepted or not (m); 0 when not tried
  bool smoothing_tried = false;    ///< the optimiser ran
  bool smoothing_accepted = false;  ///< its path was valid and short enough, and is the result
  int smoothing_evaluations = 0;    ///< objective evaluations the optimiser used
  double planner_time_s = 0.0;      ///< wall-clock time inside the OMPL planner (s)
  double postprocess_time_s = 0.0;  ///< wall-clock time simplifying and smoothing (s)
  bool guided = false;              ///< a guide path steered the samplers
  double guide_length = 0.0;        ///< length of the guide path (m); 0 without one
  bool seeded = false;              ///< the taut guide passed the motion check: a first solution
  bool planner_solved = false;      ///< the OMPL planner found an exact solution itself
  bool seed_kept = false;  ///< the post-processed solution was the seed, not the planner's own
  std::uint64_t iterations = 0;  ///< termination-condition evaluations of the planner (its work)
  bool time_capped = false;      ///< the wall-clock cap stopped some step (status TimeCap)
};

/// \brief Sampling-based global planning with OMPL (Sucan, Moll & Kavraki, "The Open Motion
/// Planning Library", IEEE RAM 2012) over an occupancy belief, with NLopt smoothing.
///
/// Validity: a state is valid when its position lies in the grid, outside blocked cells (occupied,
/// and unknown unless unknown_is_free), at an exact Euclidean distance of at least
/// robot_radius + clearance_margin from every blocked cell's square. A mapping::DistanceMap gives
/// cheap bounds; the exact distance is computed only near that threshold. Motions are certified
/// continuously by stepping along them by the clearance surplus (sphere tracing; steps no shorter
/// than a hundredth of a cell, so the certified clearance is within 0.005 cells of the
/// requirement), never longer than collision_check_resolution.
///
/// Before sampling, plan() proves "no path" when no 8-connected chain of cells that could hold a
/// valid point joins start and goal, and reports NoPath at once; otherwise a sampling planner that
/// finds nothing within the request's work budget reports Timeout. Asymptotically optimal planners
/// use the whole work budget (PlanRequest::iterations, counted as evaluations of the termination
/// condition): the objectives keep OMPL's default cost threshold (never satisfied).
///
/// Post-processing: OMPL's PathSimplifier (for the clearance objective only its cost-aware
/// shortcuts and perturbations, ten rounds at most), which stops when a round improves nothing;
/// in R2 and SE2 with the length objective, greedy line-of-sight shortcuts over the path densified
/// at one cell. Then, in R2 and SE2, the path is densified and its interior
/// positions optimised with NLopt L-BFGS: length + curvature weight * sum |second difference|^2 /
/// h^3 + clearance weight * sum of squared shortfalls below radius + margin + buffer (+ the
/// objective's clearance integral). The smoothed path replaces the simplified one only if it
/// passes pathValid() and its cost (length, or length + clearance term) grew by at most
/// smooth_max_length_increase. SE2 headings are free (the robot turns in place): output headings
/// follow the path. Dubins and Reeds-Shepp paths are not re-optimised and come out sampled at
/// curve_spacing.
///
/// With the clearance objective the informed planners sample uniformly: OMPL's ellipse bounds
/// length, not this cost. Outside R2, path-length informed sampling uses rejection sampling
/// (BIT* in SE(2) with OMPL 1.5's direct sampler misses part of the informed set).
///
/// Determinism: every step is bounded by work (the planner's iterations, the shortcuts' O(n log n)
/// checks, the optimiser's evaluations), never by the clock, so the path depends on the inputs,
/// the seed and the budget alone. The request's time limit is an outer cap: a query that reaches
/// it anywhere stops there and reports PlanStatus::TimeCap (with the path found so far).
/// OMPL draws from one process-wide seed generator. Each plan() re-seeds it from
/// (seed, number of earlier plan() calls of this planner), so the k-th query of a planner gives the
/// same path in any process and whatever other planners ran before, provided no other thread uses
/// OMPL at the same time. OMPL's console output is limited to errors on first construction.
class OmplPlanner final : public GlobalPlanner {
 public:
  /// \brief A planner over a snapshot of `belief`. Throws InputError on a bad config.
  explicit OmplPlanner(const world::OccupancyGrid& belief, OmplPlannerConfig config = {});
  /// \brief A planner over the belief's projection onto its window.
  static OmplPlanner fromMap(const mapping::OccupancyMap& map, OmplPlannerConfig config = {});
  ~OmplPlanner() override;
  OmplPlanner(OmplPlanner&&) noexcept;
  OmplPlanner& operator=(OmplPlanner&&) noexcept;

  PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                  const PlanRequest& request) override;
  /// \brief plan() guided by `guide` (a polyline from near the start to near the goal) instead
  /// of the grid search, whatever config().guidance.enabled says; the guide may be stale (the
  /// map changed since it was found).
  PlanResult planAlong(const world::Pose2D& start, const world::Pose2D& goal,
                       const PlanRequest& request, const std::vector<world::Vec2>& guide);
  /// \brief The planner's name: "+guided" (tube and seed) or "+tube" (tube only) when guided,
  /// then the space when it is not R2 ("RRTConnect", "BITstar+guided", "BITstar-se2").
  std::string name() const override;

  /// \brief Refreshes the belief after the online map changed. A grid of the same size and origin
  /// updates the distances only near changed cells; any other grid replaces the map. Returns true.
  bool updateMap(const world::OccupancyGrid& belief) override;
  /// \brief Whether every point of the polyline keeps `radius` (robot radius + margin, m) of
  /// clearance under the current map and stays inside it.
  bool pathValid(const std::vector<world::Pose2D>& path, double radius) const;
  /// \brief Exact distance (m) from p to the nearest blocked cell, capped at max_clearance; 0 in a
  /// blocked cell or outside the map.
  double clearance(world::Vec2 p) const;

  const OmplPlannerConfig& config() const;
  /// \brief Diagnostics of the last plan().
  const OmplPlanStats& lastPlanStats() const;

  /// \brief Names accepted in OmplPlannerConfig::planner.
  static const std::vector<std::string>& plannerNames();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hybridnav::planning
