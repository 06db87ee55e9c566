#pragma once

// Shared by the example programs: a navigation method with the shipped policy, one run of a
// scene under it, the result printed and drawn. Each example is a short main() on top.
#include <cstdio>
#include <filesystem>
#include <string>

#include "hybridnav/bench/run_pictures.hpp"
#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/compose/navigation_runs.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/scene.hpp"
#include "hybridnav/world/scene_io.hpp"

namespace hybridnav::examples {

/// \brief The repository's data folder (where scenes and the shipped policy live).
inline std::filesystem::path dataDir() {
  return HYBRIDNAV_EXAMPLES_DATA_DIR;
}

/// \brief The defaults every entry point shares (compose::MethodSpec: the default planner,
/// RRT-Connect guided by A*, and the robot's shipped policy), with the policy file found in
/// this repository's data folder wherever the example runs from.
inline compose::MethodSpec shippedMethod() {
  compose::MethodSpec method;
  method.policy = dataDir() / "policies" / "td3_clean.safetensors";
  return method;
}

/// \brief One run of the scene under the method (seed 1): prints the scores, writes the
/// picture. Returns 0 when the goal was reached without a collision.
inline int driveAndReport(const world::Scene& scene, const compose::MethodSpec& method,
                          const std::string& png) {
  const std::vector<compose::RunRow> rows = compose::runNavigation(
      {{scene, 1}}, method,
      [&](std::size_t, const world::Scene& s, const planning::NavigationResult& result,
          const compose::RunRow& row) {
        bench::SceneCanvas canvas(s);
        bench::drawRun(canvas, s, result, row);
        canvas.writePng(png);
        std::printf("%-12s %-10s %-10s %-6s %-8s %-10s %-10s\n", "scene", "distance", "collisions",
                    "goal", "time", "nav score", "barn score");
        const world::TrajectoryScore& score = row.score;
        std::printf("%-12s %-10.2f %-10d %-6s %-8.1f %-10.1f %-10.3f\n", s.name.c_str(),
                    score.distance, score.collisions, score.goal_reached ? "yes" : "no", score.time,
                    score.navigation_score, score.barn_score_k2);
        std::printf("picture: %s  (%.3f s of wall time for %.1f s simulated)\n", png.c_str(),
                    result.wall_time_s, score.time);
      });
  return rows.front().score.success ? 0 : 1;
}

/// \brief The office, warehouse and maze examples: a shipped scene under the shipped policy,
/// the LiDAR missing a quarter of its field of view, collisions counted (not fatal).
inline int runDamagedSensorExample(const std::string& scene_name, int argc, char** argv) {
  const world::Scene scene = world::loadScene(dataDir() / "scenes" / (scene_name + ".yaml"));
  compose::MethodSpec method = shippedMethod();
  method.corruption = "sectors:fraction=25%,k=2";
  return driveAndReport(scene, method, argc > 1 ? argv[1] : scene_name + ".png");
}

}  // namespace hybridnav::examples
