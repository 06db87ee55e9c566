// `hybridnav study NAME`: the experiments of the papers behind hybridnav, one command each.
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "hybridnav/bench/study_plots.hpp"
#include "hybridnav/compose/laser_study.hpp"
#include "hybridnav/compose/studies.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"
#include "json.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<int> percentList(const std::string& s) {
  std::vector<int> out;
  for (const std::string& item : splitList(s)) {
    std::size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < 0 || v > 90)
      throw UsageError("--fractions: " + core::quote(item) + " is not a percentage in [0, 90]");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError("--fractions needs at least one percentage");
  return out;
}

nlohmann::json lineJson(const compose::RobustnessLine& l) {
  return {{"scenes", l.scenes},
          {"controller", l.controller},
          {"repaired", l.repaired},
          {"success", l.success},
          {"collisions_per_run", l.collisions_per_run}};
}

int runRobustness(int argc, char** argv) {
  Args args;
  args.option("clean",
              "policy trained without damage (default data/policies/td3_clean.safetensors; "
              "with --robot jackal data/policies/ppo_jackal_clean.safetensors)")
      .option("damaged",
              "policy trained with damage (default data/policies/td3_local.safetensors; with "
              "--robot jackal data/policies/ppo_jackal.safetensors)")
      .option("static", "Scene 1: static scene files, comma separated",
              "data/scenes/office_01.yaml,data/scenes/warehouse_01.yaml,data/scenes/maze_01.yaml")
      .option("dynamic", "Scene 2: scenes with pedestrians, comma separated",
              "data/scenes/crowd_01.yaml,data/scenes/crowd_02.yaml,data/scenes/crowd_03.yaml")
      .option("fractions", "dead fractions of the field of view (%), comma separated", "0,10,25,40")
      .option("runs", "runs per scene file (generated scenes: a new layout each)", "10")
      .option("seed", "seed of the first run", "1")
      .option("robot", "robot profile (default: the scenes' own robot)")
      .option("planner", "global planner of every method", compose::MethodSpec{}.planner)
      .option("png", "the study's picture")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 2);
  if (args.has("help")) {
    std::cout << "usage: hybridnav study robustness [--clean P] [--damaged P] [--png OUT] "
                 "[options]\n\nThe imperfect-sensor study: success against the dead fraction "
                 "of the LiDAR's field of view\n(two dead sectors per episode) for a "
                 "clean-trained and a damage-trained policy and DWA,\non static scenes (Scene "
                 "1) and scenes with pedestrians (Scene 2), with the dead beams\nhanded to "
                 "the controller raw (0) or repaired from the robot's map.\n\n"
              << args.help();
    return 0;
  }
  args.requireOutputFolders({"png"});
  compose::RobustnessConfig c;
  // The twins of one training setup: the disc's TD3 pair, or the Jackal's PPO pair.
  const bool jackal = args.get("robot") == "jackal";
  c.clean_policy = args.has("clean") ? args.get("clean")
                   : jackal          ? "data/policies/ppo_jackal_clean.safetensors"
                                     : "data/policies/td3_clean.safetensors";
  c.damaged_policy = args.has("damaged") ? args.get("damaged")
                     : jackal            ? "data/policies/ppo_jackal.safetensors"
                                         : "data/policies/td3_local.safetensors";
  for (const auto& f : splitList(args.get("static"))) c.static_scenes.push_back(f);
  for (const auto& f : splitList(args.get("dynamic"))) c.dynamic_scenes.push_back(f);
  c.dead_percent = percentList(args.get("fractions"));
  c.runs = static_cast<int>(args.getInt("runs", 1, 1000));
  c.seed = args.getSeed("seed");
  c.robot = args.get("robot");
  c.planner = args.get("planner");
  Progress progress("study robustness", 1, "runs");
  const std::vector<compose::RobustnessLine> lines =
      compose::runRobustnessStudy(c, [&](long done, long total) { progress.update(done, total); });
  progress.finish();
  if (args.has("png")) bench::drawRobustness(args.get("png"), c, lines);
  if (args.has("json")) {
    nlohmann::json out = {{"dead_percent", c.dead_percent}, {"lines", nlohmann::json::array()}};
    for (const auto& l : lines) out["lines"].push_back(lineJson(l));
    std::cout << Json::report(out) << '\n';
    return 0;
  }
  std::vector<std::string> header{"scenes", "controller", "dead beams"};
  for (int p : c.dead_percent) header.push_back(std::to_string(p) + " % dead");
  Table t(header);
  for (const auto& l : lines) {
    std::vector<std::string> row{l.scenes, l.controller, l.repaired ? "repaired" : "raw"};
    for (std::size_t k = 0; k < l.success.size(); ++k)
      row.push_back(fmt("%.0f %% (%.2f)", 100 * l.success[k], l.collisions_per_run[k]));
    t.add(row);
  }
  std::cout << "success rate (collisions per run), " << c.runs << " runs per scene file\n";
  t.print();
  if (args.has("png")) std::cout << "picture: " << args.get("png") << '\n';
  return 0;
}

nlohmann::json tasksJson(const std::vector<compose::MethodTasks>& methods) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : methods) {
    nlohmann::json tasks = nlohmann::json::array();
    for (const auto& t : m.tasks)
      tasks.push_back({{"task", t.task},
                       {"episodes", t.evaluation.episodes},
                       {"success_rate", t.evaluation.success_rate},
                       {"collision_rate", t.evaluation.collision_rate},
                       {"timeout_rate", t.evaluation.timeout_rate},
                       {"mean_return", t.evaluation.mean_return}});
    out.push_back({{"method", m.method},
                   {"policy", m.policy.string()},
                   {"train_seconds", m.train_seconds},
                   {"tasks", tasks}});
  }
  return out;
}

void printTasks(const std::vector<compose::MethodTasks>& methods, int episodes) {
  std::vector<std::string> header{"method"};
  for (const auto& t : methods.front().tasks) header.push_back(t.task);
  header.push_back("mean");
  Table table(header);
  for (const auto& m : methods) {
    std::vector<std::string> row{m.method};
    double sum = 0.0;
    for (const auto& t : m.tasks) {
      row.push_back(fmt("%.0f %%", 100 * t.evaluation.success_rate));
      sum += t.evaluation.success_rate;
    }
    row.push_back(fmt("%.1f %%", 100 * sum / static_cast<double>(m.tasks.size())));
    table.add(row);
  }
  std::cout << "success rate per task, " << episodes << " episodes each\n";
  table.print();
}

/// study tasks | hard-mode | unseen-obstacles | transfer: the laser-navigation experiments.
int runLaser(const std::string& name, int argc, char** argv) {
  Args args;
  args.option("configs", "folder of the laser_*.yaml training configs", "data/configs")
      .option("out", "folder for the trained policies and their logs", "out/laser-nav")
      .option("episodes", "evaluation episodes per task", name == "unseen-obstacles" ? "25" : "50")
      .option("steps", "training steps of every method (default: each config's)")
      .option("png", "transfer: the two learning curves")
      .flag("retrain", "train even when the out folder already holds a method's policy")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 2);
  if (args.has("help")) {
    std::cout << "usage: hybridnav study " << name
              << " [--out DIR] [--episodes N] [--retrain] [--json]\n\n"
                 "The laser-navigation study on the office tasks "
                 "(data/configs/office_tasks_env.yaml): end-to-end\nDDPG (the task's goal), "
                 "DDPG with the global path's local target (ADDPG) and asynchronous PPO\nwith "
                 "a worker per task, trained once into --out and evaluated task by task. "
                 "hard-mode starts\nnear the corridor facing away from the target; "
                 "unseen-obstacles adds three discs on the\npath that the planner does not "
                 "know; transfer trains APPO on the warehouse tasks from the\noffice policy "
                 "and from scratch.\n\n"
              << args.help();
    return 0;
  }
  args.requireOutputFolders({"png"});
  compose::LaserStudyConfig c;
  c.config_dir = args.get("configs");
  c.out_dir = args.get("out");
  c.episodes = static_cast<int>(args.getInt("episodes", 1, 10'000));
  if (args.has("steps")) c.steps = args.getInt("steps", 1, learning::kMaxTrainSteps);
  c.retrain = args.has("retrain");
  Progress progress("study " + name, 1, "methods");
  const auto report = [&](long done, long total) { progress.update(done, total); };
  std::vector<compose::MethodTasks> methods;
  if (name == "transfer") {
    methods = compose::laserTransferStudy(c, report);
    if (args.has("png")) bench::drawLaserTransfer(args.get("png"), c, methods);
  } else {
    const std::string overrides = name == "hard-mode"          ? "goals: {hard_starts: true}"
                                  : name == "unseen-obstacles" ? "unseen_obstacles: {count: 3}"
                                                               : "";
    methods = compose::laserTasksStudy(c, overrides, report);
  }
  progress.finish();
  if (args.has("json")) {
    std::cout << Json::report({{"study", name}, {"methods", tasksJson(methods)}}) << '\n';
    return 0;
  }
  printTasks(methods, c.episodes);
  if (args.has("png")) std::cout << "picture: " << args.get("png") << '\n';
  return 0;
}

}  // namespace

int runStudy(int argc, char** argv) {
  const std::string names = "robustness, tasks, hard-mode, unseen-obstacles, transfer";
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << "usage: hybridnav study NAME [options]   (hybridnav study NAME --help)\n\n"
                 "studies:\n  robustness        success against the dead fraction of the "
                 "field of view for clean- and\n                    damage-trained policies, "
                 "static and pedestrian scenes, raw and repaired scans\n  tasks             "
                 "end-to-end DDPG, ADDPG and APPO on the four office tasks, per task\n  "
                 "hard-mode         the same from hard starts (near the corridor, facing away)\n"
                 "  unseen-obstacles  the same with obstacles the global plan does not know\n"
                 "  transfer          APPO office -> warehouse with --init against from "
                 "scratch, curves\n";
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  if (name == "robustness") return runRobustness(argc, argv);
  if (name == "tasks" || name == "hard-mode" || name == "unseen-obstacles" || name == "transfer")
    return runLaser(name, argc, argv);
  throw UsageError("unknown study " + core::quote(name) + " (studies: " + names + ")");
}

}  // namespace hybridnav::cli
