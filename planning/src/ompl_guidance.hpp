// Internal: the OMPL samplers of the heuristic-search guidance (GuidanceConfig).
#pragma once

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/util/RandomNumbers.h>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/world/geometry.hpp"

namespace hybridnav::planning::detail {
namespace ob = ompl::base;
using world::Vec2;

/// The points within `radius` of a polyline, clipped to the box [lo, hi].
class Tube {
 public:
  /// Throws InputError on an empty path or a non-positive radius.
  Tube(std::vector<Vec2> path, double radius, Vec2 lo, Vec2 hi);
  /// A point at arc length uniform on the path, moved uniformly within the disc of `radius`, then
  /// projected onto the box (which moves it no farther from the path, the path being inside).
  Vec2 sample(ompl::RNG& rng) const;
  /// Distance from p to the polyline.
  double distance(Vec2 p) const;
  double radius() const { return radius_; }
  const std::vector<Vec2>& path() const { return path_; }

 private:
  std::vector<Vec2> path_;
  std::vector<double> cumulative_;  // arc length at each vertex
  double radius_;
  Vec2 lo_, hi_;
};

/// A state sampler allocator for the space (R2, or SE2 and its subclasses): sampleUniform draws a
/// share `fraction` of its states in the tube (SE2 headings uniform), the rest and every
/// near / Gaussian sample from the space's default sampler.
ob::StateSamplerAllocator guidedStateSamplerAllocator(std::shared_ptr<const Tube> tube,
                                                      double fraction, bool is_r2);

/// An informed sampler over `base` (the objective's own): both sampleUniform overloads cap their
/// cost bound at `bound` (a valid solution's cost, or infinity) and draw a share `fraction` of
/// their states in the tube, kept only when start-to-state plus state-to-goal heuristic cost lies
/// in the requested slice (a few tries, then base); the rest come from base.
ob::InformedSamplerPtr guidedInformedSampler(const ob::ProblemDefinitionPtr& pdef,
                                             unsigned int max_calls, ob::InformedSamplerPtr base,
                                             std::shared_ptr<const Tube> tube, double fraction,
                                             bool is_r2, double bound);

/// The grid search of the guidance: the grid planner's path on its map with the cells blocked
/// within `required` (m) of a blocked cell, start and goal exact, within `time_limit` (s);
/// nullopt when it finds none (or the start's or goal's cell is blocked).
std::optional<std::vector<Vec2>> gridGuide(GridPlanner& grid, Vec2 start, Vec2 goal,
                                           double required, double time_limit,
                                           const std::function<bool()>& cancel);

}  // namespace hybridnav::planning::detail
