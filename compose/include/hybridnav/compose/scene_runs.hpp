#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/world/scene_io.hpp"

/// The runs of every scene source, as runNavigation takes them.
namespace hybridnav::compose {

/// \brief `runs` runs of a loaded scene: a generated scene gives each run its own layout,
/// start and goal (generator seed + run), a fixed one repeats; run r is seeded seed + r.
std::vector<NavigationScene> sceneRuns(const world::LoadedScene& loaded, int runs,
                                       std::uint64_t seed);

/// \brief `runs` runs of each BARN world of `folder` (world::loadBarnScene), run r of a world
/// seeded seed + r.
std::vector<NavigationScene> barnRuns(const std::filesystem::path& folder,
                                      const std::vector<int>& worlds, int runs, std::uint64_t seed);

}  // namespace hybridnav::compose
