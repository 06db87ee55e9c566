#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/world/geometry.hpp"

namespace hybridnav::planning {

/// \brief Heuristic-search guidance of an OmplPlanner: a grid search on the inflated belief
/// first, then OMPL steered by its path.
///
/// 1. The grid search (A* or Theta*, GridPlanner) runs on the belief with the cells blocked whose
///    centres lie closer than robot radius + margin to a blocked cell, from the start's cell to
///    the goal's, with a share of the time limit.
/// 2. Tube sampling: the planner's state sampler (the space's StateSamplerAllocator) and, for the
///    informed planners, the objective's informed sampler draw a share `tube_fraction` of their
///    samples inside the tube of `tube_radius_cells` cells plus the required clearance around
///    that path (a point uniform by arc length on the path, moved uniformly within the tube's
///    disc, kept inside the map), the rest from OMPL's own samplers. The uniform share keeps the
///    planner probabilistically complete when the tube is wrong (a door closed since the search).
/// 3. First solution (`seed_solution`): the grid path, pulled taut, is added to the problem
///    definition as a solution when the exact motion check accepts it on the current map; the
///    informed samplers then draw only where a path shorter than it can pass (their cost bound
///    is at most the seed's cost, so BIT* and Informed RRT* prune at once), and the best solution
///    the problem definition holds is post-processed. A seed the map refutes is dropped and the
///    samplers keep OMPL's own bound.
struct GuidanceConfig {
  bool enabled = false;                         ///< run the grid search and guide the planner
  GridAlgorithm search = GridAlgorithm::AStar;  ///< grid search of step 1
  double tube_radius_cells = 1.5;               ///< tube half-width beyond the clearance (cells)
  double tube_fraction = 0.9;                   ///< share of samples drawn in the tube, [0, 1)
  bool seed_solution = true;                    ///< hand the grid path over as a first solution
  /// \brief Throws InputError on a value outside its range.
  void validate() const;
};

/// \brief Positions drawn by the guided state sampler of an R2 planner over the map box
/// [lo, hi], for a guide polyline and tube radius (m), seeded: the sampler OmplPlanner installs,
/// run on its own (diagnostics and tests).
std::vector<world::Vec2> sampleGuidedPositions(const std::vector<world::Vec2>& guide,
                                               double tube_radius, world::Vec2 lo, world::Vec2 hi,
                                               double tube_fraction, std::size_t count,
                                               std::uint32_t seed);

}  // namespace hybridnav::planning
