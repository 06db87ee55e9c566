#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/compose/scene_runs.hpp"
#include "hybridnav/world/scene_io.hpp"

namespace hybridnav::compose {

/// \brief Progress of a long study: done and total runs.
using StudyProgress = std::function<void(long done, long total)>;

/// \brief The imperfect-sensor study: success against the dead fraction of the field of view,
/// for a clean-trained and a damage-trained policy, on static scenes (Scene 1) and static +
/// pedestrian scenes (Scene 2), with the damaged beams handed raw (0) or repaired from the
/// robot's map, and DWA as the reference.
struct RobustnessConfig {
  std::filesystem::path clean_policy;                 ///< trained without damage
  std::filesystem::path damaged_policy;               ///< trained with damage
  std::vector<std::filesystem::path> static_scenes;   ///< Scene 1
  std::vector<std::filesystem::path> dynamic_scenes;  ///< Scene 2
  std::vector<int> dead_percent{0, 10, 25, 40};       ///< of the field of view, in 2 sectors
  int runs = 10;                                      ///< per scene file
  std::uint64_t seed = 1;
  std::string robot;                           ///< robot profile ("" the scenes' own)
  std::string planner = MethodSpec{}.planner;  ///< global planner of every method
  void validate() const;
};

/// \brief One line of the study: a method and mode over the scene set, one success rate per
/// dead fraction (and the collision rate beside it).
struct RobustnessLine {
  std::string scenes;      ///< "static" or "dynamic"
  std::string controller;  ///< "clean", "damaged" or "dwa"
  bool repaired = false;   ///< dead beams filled from the map
  std::vector<double> success, collisions_per_run;
};

/// \brief The corruption spec of a dead fraction: two sectors covering it ("" for 0 %).
std::string deadSectorSpec(int percent);

std::vector<RobustnessLine> runRobustnessStudy(const RobustnessConfig& config,
                                               const StudyProgress& progress = {});

}  // namespace hybridnav::compose
