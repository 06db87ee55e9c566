#pragma once

// Shared by the example programs: load the shipped policy, drive one scene with it and print
// the result. Each example is a short main() on top of these few lines.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "hybridnav/bench/navigation_runs.hpp"
#include "hybridnav/learning/observation.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/td3_controller.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/scene.hpp"
#include "hybridnav/world/scene_io.hpp"

namespace hybridnav::examples {

/// \brief The repository's data folder (where scenes and the shipped policy live).
inline std::filesystem::path dataDir() {
  return HYBRIDNAV_EXAMPLES_DATA_DIR;
}

/// \brief The shipped TD3 local policy (the clean-trained one of the pair, the navigation
/// default) as a controller for this scene's LiDAR.
inline learning::Td3Controller shippedController(const world::Scene& scene) {
  const learning::LoadedPolicy policy =
      learning::loadPolicy(dataDir() / "policies" / "td3_clean.safetensors");
  const learning::NavSpec spec = learning::NavSpec::fromJson(policy.spec_json);
  spec.requireSensor(scene.lidar);
  return learning::Td3Controller(policy.actor, spec);
}

/// \brief Plans with the default planner (planning::kDefaultPlanner, RRT-Connect guided by A*),
/// tracks with the controller, scores with FCL, prints the run and writes the picture. Returns 0
/// when the goal was reached without a collision.
inline int driveAndReport(const world::Scene& scene, planning::LocalController& controller,
                          const world::SimulatorConfig& sim_config,
                          const planning::NavigatorConfig& nav_config, const std::string& png) {
  world::Simulator sim(scene, sim_config);
  const auto planner =
      planning::makePlanner(planning::kDefaultPlanner, scene.grid,
                            {.unknown_is_free = nav_config.map_mode == planning::MapMode::Unknown});
  planning::Navigator navigator(*planner, controller, nav_config);
  const planning::NavigationResult result = navigator.run(sim, 1);
  const bench::RunRow row = bench::scoreRun(0, scene, result, bench::referenceLength(scene));
  const auto& s = row.score;
  std::printf("%-12s %-10s %-10s %-6s %-8s %-10s %-10s\n", "scene", "distance", "collisions",
              "goal", "time", "nav score", "barn score");
  std::printf("%-12s %-10.2f %-10d %-6s %-8.1f %-10.1f %-10.3f\n", scene.name.c_str(), s.distance,
              s.collisions, s.goal_reached ? "yes" : "no", s.time, s.navigation_score,
              s.barn_score_k2);
  bench::SceneCanvas canvas(scene);
  bench::drawRun(canvas, scene, result, row);
  canvas.writePng(png);
  std::printf("picture: %s  (%.3f s of wall time for %.1f s simulated)\n", png.c_str(),
              result.wall_time_s, s.time);
  return s.success ? 0 : 1;
}

/// \brief The office, warehouse and maze examples: a shipped scene under the shipped policy,
/// the LiDAR missing a quarter of its field of view, collisions counted (not fatal).
inline int runDamagedSensorExample(const std::string& scene_name, int argc, char** argv) {
  const world::Scene scene = world::loadScene(dataDir() / "scenes" / (scene_name + ".yaml"));
  learning::Td3Controller td3 = shippedController(scene);
  world::SimulatorConfig sim;
  sim.collision_mode = world::CollisionMode::StopAndCount;
  sim.corruption = "sectors:fraction=25%,k=2";
  planning::NavigatorConfig nav;
  nav.waypoints = {1.5, 0.6};
  return driveAndReport(scene, td3, sim, nav, argc > 1 ? argv[1] : scene_name + ".png");
}

}  // namespace hybridnav::examples
