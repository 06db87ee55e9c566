// Explore: map an unknown office floor while driving. The robot starts knowing nothing; it
// picks the nearest frontier of the OctoMap it builds from its LiDAR, the default planner
// (RRT-Connect guided by A*) plans through the belief (unknown space treated as free), the
// shipped TD3 policy tracks the waypoints, and so on until no reachable frontier is left. Writes
// the map as .bt and a picture.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "example_support.hpp"
#include "hybridnav/planning/explorer.hpp"
#include "hybridnav/planning/planner_registry.hpp"

int main(int argc, char** argv) try {
  namespace hn = hybridnav;
  const std::string out = argc > 1 ? argv[1] : "explore";
  const hn::world::Scene scene =
      hn::world::loadScene(hn::examples::dataDir() / "scenes" / "explore_01.yaml");
  const hn::compose::ExplorationRun run =
      hn::compose::runExploration(scene, hn::examples::shippedMethod(), 1);
  const hn::planning::ExplorationResult& result = run.result;

  std::printf("%-4s %-16s %-9s %-9s %-13s %-8s\n", "leg", "frontier goal", "cells", "route m",
              "outcome", "time s");
  for (std::size_t k = 0; k < result.legs.size(); ++k) {
    const auto& leg = result.legs[k];
    std::printf("%-4zu (%5.2f, %5.2f)   %-9zu %-9.2f %-13s %-8.1f\n", k + 1, leg.goal.x, leg.goal.y,
                leg.frontier_cells, leg.path_distance, hn::planning::legOutcomeName(leg.outcome),
                leg.end_time);
  }
  const hn::world::TrajectoryScore& score = run.score;
  std::printf(
      "explored %.1f %% of the free space in %.1f s (%zu goals, %s), %.1f m driven, "
      "%d collisions\n",
      100.0 * result.explored_fraction, score.time, result.legs.size(),
      result.complete ? "no reachable frontier left" : "stopped early", score.distance,
      score.collisions);
  result.map->save(out + ".bt");
  hn::bench::SceneCanvas canvas(scene);
  hn::bench::drawExploration(canvas, scene, result, score.contacts);
  canvas.writePng(out + ".png");
  std::printf("map: %s.bt  picture: %s.png  (%.2f s of wall time)\n", out.c_str(), out.c_str(),
              result.navigation.wall_time_s);
  return result.explored_fraction >= 0.9 ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "explore: " << e.what() << '\n';
  return 2;
}
