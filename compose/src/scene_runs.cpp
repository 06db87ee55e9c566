// The runs of every scene source.
#include "hybridnav/compose/scene_runs.hpp"

#include <variant>

#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/generators.hpp"

namespace hybridnav::compose {

std::vector<NavigationScene> sceneRuns(const world::LoadedScene& loaded, int runs,
                                       std::uint64_t seed) {
  std::vector<NavigationScene> out;
  for (int r = 0; r < runs; ++r) {
    NavigationScene ns{loaded.scene, seed + static_cast<std::uint64_t>(r)};
    if (const auto* gen = std::get_if<world::GeneratorSource>(&loaded.map); gen && r > 0) {
      world::Scene s = world::generateScene(gen->config, gen->seed + static_cast<std::uint64_t>(r),
                                            loaded.scene.robot, loaded.scene.lidar);
      s.name = loaded.scene.name;
      s.goal_tolerance = loaded.scene.goal_tolerance;
      s.time_limit = loaded.scene.time_limit;
      s.unseen_obstacles = loaded.scene.unseen_obstacles;
      ns.scene = std::move(s);
    }
    out.push_back(std::move(ns));
  }
  return out;
}

std::vector<NavigationScene> barnRuns(const std::filesystem::path& folder,
                                      const std::vector<int>& worlds, int runs,
                                      std::uint64_t seed) {
  std::vector<NavigationScene> out;
  for (int w : worlds)
    for (int r = 0; r < runs; ++r)
      out.push_back({world::loadBarnScene(folder, w), seed + static_cast<std::uint64_t>(r)});
  return out;
}

}  // namespace hybridnav::compose
