#pragma once

#include <functional>
#include <vector>

#include "clearance_field.hpp"
#include "hybridnav/world/geometry.hpp"

namespace hybridnav::planning::detail {

/// Weights and limits of smoothPath().
struct SmoothingSettings {
  double spacing = 0.1;            // vertex spacing of the densified path (m)
  double curvature_weight = 0.01;  // weight of sum |p[k+1] - 2 p[k] + p[k-1]|^2 / spacing^3 (m^2)
  double clearance_weight = 1000;  // weight of sum max(0, target - clearance)^2 (1/m)
  double target_clearance = 0.0;   // clearance below which the penalty starts (m)
  double objective_clearance_weight =
      0.0;                     // w of the planner's w * integral ds / (clearance + cell)
  int max_evaluations = 300;   // objective evaluations
  double max_time_s = 0.1;     // wall-clock limit (s)
  std::function<bool()> stop;  // polled at each evaluation; true stops early
};

/// The optimiser's path and its effort.
struct SmoothingOutcome {
  std::vector<world::Vec2> points;  // start ... goal, endpoints unchanged
  int evaluations = 0;
};

/// Integral of ds / (clearance + cell) along the polyline, clearance from the distance map's
/// estimate, trapezoid rule at about one cell (1).
double clearanceIntegral(const std::vector<world::Vec2>& path, const ClearanceField& field);

/// Greedy line-of-sight shortcuts ("string pulling"): on the path densified at `spacing`, jumps
/// from each kept vertex to the farthest vertex it can see, found by doubling then bisection
/// (visibility is not monotone along a path, so this is a heuristic; every kept segment is
/// checked). Endpoints unchanged.
std::vector<world::Vec2> pullTaut(const std::vector<world::Vec2>& path, double spacing,
                                  const std::function<bool(world::Vec2, world::Vec2)>& visible);

/// Inserts vertices so that no segment is longer than `spacing`.
std::vector<world::Vec2> densify(const std::vector<world::Vec2>& path, double spacing);

/// Optimises the interior vertices of the densified path with NLopt L-BFGS, minimising
/// length + curvature + clearance penalty (+ the planner's clearance integral when its weight is
/// positive); analytic gradients for length and curvature, central differences of the
/// clearance for the rest. Returns the best point the optimiser
/// evaluated, also when it stops on a round-off error or the time limit.
SmoothingOutcome smoothPath(const std::vector<world::Vec2>& path, const ClearanceField& field,
                            const SmoothingSettings& settings);

}  // namespace hybridnav::planning::detail
