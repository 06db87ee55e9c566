#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hybridnav/planning/explorer.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/world/scene.hpp"
#include "hybridnav/world/scoring.hpp"

namespace hybridnav::compose {

/// \brief One navigation run, scored against the true scene.
struct RunRow {
  int run = 0;
  std::string scene;
  world::TrajectoryScore score;
  int replans = 0;
  double wall_time_s = 0.0;
  int steps = 0;                 ///< control steps driven
  int filter_interventions = 0;  ///< commands the safety filter replaced (0 without one)
  int unseen_obstacles = 0;      ///< obstacles put on the route that the map did not hold
};

/// \brief Averages over runs.
struct RunSummary {
  int runs = 0;
  double success_rate = 0.0;    ///< goal reached without a collision
  double collision_rate = 0.0;  ///< runs with at least one collision
  double timeout_rate = 0.0;    ///< runs that did not reach the goal in time
  double collisions_per_run = 0.0;
  double mean_navigation_score = 0.0;  ///< percent
  double mean_barn_score_k2 = 0.0;
  double mean_barn_score_k4 = 0.0;
  double mean_spl = 0.0;
  double mean_distance = 0.0;     ///< m
  double mean_time = 0.0;         ///< s, simulated
  double mean_wall_time_s = 0.0;  ///< s
  double filter_interventions_per_run = 0.0;
  double filter_step_fraction = 0.0;  ///< replaced commands over all control steps
};

/// \brief The reference length of a scene: its own (e.g. BARN's L) when it has one,
/// otherwise shortestPathLength() (m); nullopt when the true map has no path.
std::optional<double> referenceLength(const world::Scene& scene);

/// \brief The shortest collision-free path from start to goal for the robot's footprint on the
/// true map (m): Theta* on the scene's grid with every cell blocked whose centre lies within the
/// footprint's bounding radius of a blocked cell, then shortened against the exact world (FCL
/// sweeps of the bounding disc against the grid and the shapes) until it wraps the obstacles'
/// corners. Computed once per world (start, goal, radius and grid cells) and cached; nullopt when
/// the map has no such path. SPL's reference.
std::optional<double> shortestPathLength(const world::Scene& scene);

/// \brief SPL's reference: the shortest way into the goal region, shortestPathLength() minus the
/// goal tolerance (a run ends once within it). Exact when the shortest path's last segment is at
/// least that long, else a lower bound; nullopt without a path.
std::optional<double> splReferenceLength(const world::Scene& scene);

/// \brief Scores a navigation result with FCL against the scene (agents as recorded); SPL
/// against splReferenceLength(), the other scores against `reference`.
RunRow scoreRun(int run, const world::Scene& scene, const planning::NavigationResult& result,
                std::optional<double> reference, const world::ScoreConfig& config = {});

RunSummary summarize(const std::vector<RunRow>& rows);

}  // namespace hybridnav::compose
