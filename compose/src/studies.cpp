// Studies that run whole method sets: the imperfect-sensor robustness study.
#include "hybridnav/compose/studies.hpp"

#include <variant>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/generators.hpp"

namespace hybridnav::compose {

using core::InputError;

void RobustnessConfig::validate() const {
  if (static_scenes.empty() && dynamic_scenes.empty())
    throw InputError("robustness study: no scenes");
  if (runs < 1 || runs > 1000) throw InputError("robustness study: runs must be in [1, 1000]");
  if (dead_percent.empty()) throw InputError("robustness study: no dead fractions");
  for (int p : dead_percent)
    if (p < 0 || p > 90)
      throw InputError("robustness study: dead fractions must be in [0, 90] %, got " +
                       std::to_string(p));
  MethodSpec method;  // the planner and robot, checked as every method checks them
  method.planner = planner;
  method.robot = robot;
  method.validate();
}

std::string deadSectorSpec(int percent) {
  return percent <= 0 ? "" : "sectors:fraction=" + std::to_string(percent) + "%,k=2";
}

std::vector<RobustnessLine> runRobustnessStudy(const RobustnessConfig& config,
                                               const StudyProgress& progress) {
  config.validate();
  struct SceneSet {
    const char* name;
    std::vector<NavigationScene> runs;
  };
  std::vector<SceneSet> sets;
  for (const auto& [name, files] :
       {std::pair{"static", &config.static_scenes}, std::pair{"dynamic", &config.dynamic_scenes}}) {
    if (files->empty()) continue;
    SceneSet set{name, {}};
    for (const auto& f : *files)
      for (auto& r : sceneRuns(world::loadSceneFile(f), config.runs, config.seed))
        set.runs.push_back(std::move(r));
    sets.push_back(std::move(set));
  }
  const std::vector<std::pair<std::string, std::filesystem::path>> controllers{
      {"clean", config.clean_policy}, {"damaged", config.damaged_policy}, {"dwa", {}}};
  long total = 0, done = 0;
  for (const SceneSet& s : sets)
    total += static_cast<long>(s.runs.size() * controllers.size() * 2 * config.dead_percent.size());
  std::vector<RobustnessLine> lines;
  for (const SceneSet& set : sets)
    for (const auto& [name, policy] : controllers)
      for (bool repaired : {false, true}) {
        RobustnessLine line{set.name, name, repaired, {}, {}};
        for (int percent : config.dead_percent) {
          MethodSpec m;
          m.controller = name == "dwa" ? "dwa" : "policy";
          m.policy = policy;
          m.corruption = deadSectorSpec(percent);
          m.fill_dead_beams = repaired;
          m.robot = config.robot;
          m.planner = config.planner;
          const RunSummary s = summarize(
              runNavigation(set.runs, m, [&](std::size_t, const auto&, const auto&, const auto&) {
                if (progress) progress(++done, total);
              }));
          line.success.push_back(s.success_rate);
          line.collisions_per_run.push_back(s.collisions_per_run);
        }
        lines.push_back(std::move(line));
      }
  return lines;
}

}  // namespace hybridnav::compose
