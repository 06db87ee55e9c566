#pragma once

#include <span>

#include "hybridnav/bench/canvas.hpp"
#include "hybridnav/compose/navigation_runs.hpp"
#include "hybridnav/planning/explorer.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/world/scene.hpp"

/// Pictures of navigation and exploration runs on a SceneCanvas.
namespace hybridnav::bench {

/// \brief Draws a run: global path and waypoints, the trajectory coloured by speed,
/// collision markers, the agents' tracks and final positions, and the kept LiDAR scans.
void drawRun(SceneCanvas& canvas, const world::Scene& scene,
             const planning::NavigationResult& result, const compose::RunRow& row);

/// \brief Draws an exploration: the belief built while driving (grey where unknown), the
/// trajectory coloured by speed, the frontier goals (blue dots), collision markers at
/// `contacts`, and the kept LiDAR scans.
void drawExploration(SceneCanvas& canvas, const world::Scene& scene,
                     const planning::ExplorationResult& result,
                     std::span<const world::Vec2> contacts = {});

}  // namespace hybridnav::bench
