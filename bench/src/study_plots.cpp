// The pictures of the studies.
#include "hybridnav/bench/study_plots.hpp"

#include <sstream>
#include <string>
#include <utility>

#include "hybridnav/bench/plot.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::bench {
namespace {

using core::InputError;

/// (step, eval_success) of the rows of a training log that hold an evaluation.
std::pair<std::vector<double>, std::vector<double>> evalCurve(const std::filesystem::path& csv) {
  std::istringstream in(core::readFile(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw InputError(csv.string() + ": no column '" + name + "'");
  };
  const std::size_t step_col = column("step"), success_col = column("eval_success");
  std::vector<double> steps, success;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line + ",");
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (cells.size() <= success_col || cells[success_col].empty()) continue;
    steps.push_back(std::stod(cells[step_col]));
    success.push_back(std::stod(cells[success_col]));
  }
  return {steps, success};
}

}  // namespace

void drawRobustness(const std::filesystem::path& path, const compose::RobustnessConfig& config,
                    const std::vector<compose::RobustnessLine>& lines) {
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
    for (const compose::RobustnessLine& l : lines) {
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

void drawLaserTransfer(const std::filesystem::path& path, const compose::LaserStudyConfig& config,
                       const std::vector<compose::MethodTasks>& methods) {
  Panel p;
  p.title = "APPO on the warehouse tasks";
  p.x_label = "environment steps";
  p.y_label = "evaluation success rate";
  p.y_range = {{0.0, 1.02}};
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const auto [steps, success] =
        evalCurve(config.out_dir / (methods[k].method + "_warehouse.csv"));
    p.series.push_back(
        {methods[k].method == "appo-init" ? "from the office policy (--init)" : "from scratch",
         steps, success, paletteColour(k), false, true});
  }
  writeChart(path, {p}, 640, 400);
}

}  // namespace hybridnav::bench
