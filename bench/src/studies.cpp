// Studies that run whole method sets: the imperfect-sensor robustness study.
#include "hybridnav/bench/studies.hpp"

#include <variant>

#include "hybridnav/bench/plot.hpp"
#include "hybridnav/world/error.hpp"
#include "hybridnav/world/generators.hpp"

namespace hybridnav::bench {

using world::InputError;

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

void RobustnessConfig::validate() const {
  if (static_scenes.empty() && dynamic_scenes.empty())
    throw InputError("robustness study: no scenes");
  if (runs < 1 || runs > 1000) throw InputError("robustness study: runs must be in [1, 1000]");
  if (dead_percent.empty()) throw InputError("robustness study: no dead fractions");
  for (int p : dead_percent)
    if (p < 0 || p > 90)
      throw InputError("robustness study: dead fractions must be in [0, 90] %, got " +
                       std::to_string(p));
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

void drawRobustness(const std::filesystem::path& path, const RobustnessConfig& config,
                    const std::vector<RobustnessLine>& lines) {
  std::vector<Panel> panels;
  for (const char* set : {"static", "dynamic"}) {
    Panel p;
    p.title =
        std::string(set == std::string("static") ? "Scene 1: static" : "Scene 2: pedestrians");
    p.x_label = "dead fraction of the field of view (%)";
    p.y_label = "success rate";
    p.y_range = {{0.0, 1.02}};
    p.x_range = {{-2.0, config.dead_percent.back() + 2.0}};
    std::size_t colour = 0;
    for (const RobustnessLine& l : lines) {
      if (l.scenes != set) continue;
      Series s;
      s.label = l.controller + (l.repaired ? ", repaired" : ", raw");
      for (std::size_t k = 0; k < l.success.size(); ++k) {
        s.x.push_back(config.dead_percent[k]);
        s.y.push_back(l.success[k]);
      }
      s.dashed = l.controller == "dwa";
      s.colour = paletteColour(l.controller == "dwa" ? 7 - (l.repaired ? 1 : 0) : colour++);
      p.series.push_back(std::move(s));
    }
    if (!p.series.empty()) panels.push_back(std::move(p));
  }
  writeChart(path, panels, 520, 380);
}

}  // namespace hybridnav::bench
