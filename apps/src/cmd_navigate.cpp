// `hybridnav navigate` and `hybridnav score`: drive scenes with planner + controller and score
// what the robot actually drove.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <variant>

#include <fmt/format.h>

#include "commands.hpp"
#include "hybridnav/bench/run_pictures.hpp"
#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/compose/navigation_runs.hpp"
#include "hybridnav/compose/scene_runs.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/map_files.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

using world::Scene;

using RunScene = compose::NavigationScene;

/// Every run of a navigate call holds its scene from the start: bounded before any is loaded.
void requireRunCount(std::size_t scenes, long runs) {
  if (static_cast<double>(scenes) * static_cast<double>(runs) > kMaxNavigationRuns)
    throw UsageError(std::to_string(scenes) + " scenes x --runs " + std::to_string(runs) +
                     " exceed the limit of " + std::to_string(kMaxNavigationRuns) + " runs");
}

std::vector<RunScene> runScenes(const Args& args, long runs, std::uint64_t seed) {
  if (args.has("barn")) {
    const std::vector<int> worlds = world::parseBarnWorlds(args.get("worlds"), "--worlds");
    requireRunCount(worlds.size(), runs);
    return compose::barnRuns(args.get("barn"), worlds, static_cast<int>(runs), seed);
  }
  return compose::sceneRuns(world::loadSceneFile(args.require("scene")), static_cast<int>(runs),
                            seed);
}

Json rowJson(const compose::RunRow& r) {
  const world::TrajectoryScore& s = r.score;
  return Json::object()
      .set("run", r.run)
      .set("scene", r.scene)
      .set("distance", s.distance)
      .set("collisions", s.collisions)
      .set("goal_reached", s.goal_reached)
      .set("success", s.success)
      .set("timeout", s.timed_out)
      .set("time", s.time)
      .set("reference_length", s.reference_length ? Json(*s.reference_length) : Json())
      .set("length_ratio", s.length_ratio)
      .set("spl_reference_length", s.spl_reference_length ? Json(*s.spl_reference_length) : Json())
      .set("spl", s.spl)
      .set("navigation_score", s.navigation_score)
      .set("barn_score", s.barn_score_k2)
      .set("barn_score_k4", s.barn_score_k4)
      .set("min_clearance", s.min_clearance)
      .set("mean_abs_angular_acceleration", s.mean_abs_angular_acceleration)
      .set("mean_abs_jerk", s.mean_abs_jerk)
      .set("replans", r.replans)
      .set("steps", r.steps)
      .set("filter_interventions", r.filter_interventions)
      .set("unseen_obstacles", r.unseen_obstacles)
      .set("wall_time_s", r.wall_time_s);
}

Json summaryJson(const compose::RunSummary& s) {
  return Json::object()
      .set("runs", s.runs)
      .set("success_rate", s.success_rate)
      .set("collision_rate", s.collision_rate)
      .set("timeout_rate", s.timeout_rate)
      .set("collisions_per_run", s.collisions_per_run)
      .set("mean_navigation_score", s.mean_navigation_score)
      .set("mean_barn_score", s.mean_barn_score_k2)
      .set("mean_barn_score_k4", s.mean_barn_score_k4)
      .set("mean_spl", s.mean_spl)
      .set("mean_distance", s.mean_distance)
      .set("mean_time", s.mean_time)
      .set("mean_wall_time_s", s.mean_wall_time_s)
      .set("filter_interventions_per_run", s.filter_interventions_per_run)
      .set("filter_step_fraction", s.filter_step_fraction);
}

void printRows(const std::vector<compose::RunRow>& rows, const compose::RunSummary& s) {
  Table t({"run", "scene", "distance", "collisions", "goal", "time", "nav score", "barn score"});
  for (const auto& r : rows)
    t.add({std::to_string(r.run), r.scene, fmt("%.2f m", r.score.distance),
           std::to_string(r.score.collisions), r.score.goal_reached ? "yes" : "no",
           fmt("%.1f s", r.score.time), fmt("%.1f", r.score.navigation_score),
           fmt("%.3f", r.score.barn_score_k2)});
  t.print();
  std::cout << fmt("\n%d runs: success %.1f %%, collision %.1f %%, timeout %.1f %%, ", s.runs,
                   100 * s.success_rate, 100 * s.collision_rate, 100 * s.timeout_rate)
            << fmt("%.2f collisions/run, navigation score %.1f, BARN score %.3f (k=4: %.3f)\n",
                   s.collisions_per_run, s.mean_navigation_score, s.mean_barn_score_k2,
                   s.mean_barn_score_k4);
}

}  // namespace

namespace {

Args navigateArgs() {
  Args args;
  args.option("scene", "scene YAML")
      .option("barn", "BARN dataset folder (instead of --scene)")
      .option("worlds", "BARN worlds: test (index % 6 == 0), train, all, or N,M,A-B", "test")
      .option("controller", "local controller: " + joinedControllerNames(),
              compose::MethodSpec{}.controller)
      .option("policy",
              std::string("trained policy (safetensors) for the learned controllers (default: "
                          "policy and td3 ") +
                  compose::kShippedPolicy + "; with --robot jackal policy and td3 " +
                  compose::kShippedJackalPolicy + ", ppo " + compose::kShippedJackalPpoPolicy + ")")
      .option("robot",
              "robot profile: disc (0.25 m, 0.5 m/s) or jackal (the BARN kit's; its LiDAR "
              "too); default: the scene's own robot")
      .flag("safety-filter",
            "check each command's arc against the scan and send the nearest safe one instead")
      .option("planner",
              "global planner (hybridnav plan-bench --help lists them; thetastar for grid "
              "Theta*)",
              compose::MethodSpec{}.planner)
      .option("map",
              "known (the scene's map), unknown (built from the LiDAR while driving), or a map "
              "file (.bt, map_server .yaml, .map, .npy) the belief starts from and the LiDAR "
              "keeps updating",
              "known")
      .option("corruption", "sensor corruption spec, e.g. sectors:fraction=25%,k=2")
      .flag("raw-scan",
            "hand damaged beams to the controller as 0 (default: filled from the robot's map)")
      .flag("no-tracking",
            "no tracks of moving obstacles (default: classified against the map and tracked; "
            "the controller gets the tracks, dead beams are filled from map and tracks)")
      .option("spacing", "waypoint spacing along the path in m (default: 1.5 for td3, else 0.5)")
      .option("switch-radius",
              "a waypoint this close counts as reached, m (default: 0.6 for td3, else 0.4)")
      .option("margin", "planned paths keep the robot radius plus this free, m",
              fmt::format("{}", compose::MethodSpec{}.margin))
      .option("runs", "runs per scene (generated scenes: a new layout per run)", "1")
      .option("seed", "seed of the first run", "1")
      .flag("require-success",
            "exit code 1 when any run fails (default: only a single run that fails)")
      .option("jobs", "threads driving runs at once (the rows do not depend on it)", "1")
      .option("png", "picture of the first run")
      .option("trajectory", "CSV of the first run's trajectory")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  return args;
}

/// The method of the command line: MethodSpec's defaults with the options given; the
/// waypoint rule of `first` (the first scene) when --spacing or --switch-radius changes it.
compose::MethodSpec navigateMethod(const Args& args, const world::Scene& first) {
  const std::string map_mode = args.get("map");
  compose::MethodSpec method;
  if (map_mode != "known" && map_mode != "unknown") {
    if (!std::filesystem::is_regular_file(map_mode))
      throw UsageError("--map must be known, unknown or a map file, got " + core::quote(map_mode) +
                       " (no such file)");
    method.prior_map = std::make_shared<const world::OccupancyGrid>(mapping::loadMapFile(map_mode));
  }
  std::optional<double> spacing, switch_radius;
  if (args.has("spacing")) spacing = args.getPositive("spacing", kMaxWaypointSpacing);
  if (args.has("switch-radius"))
    switch_radius = args.getPositive("switch-radius", kMaxWaypointSpacing);
  method.planner = args.get("planner");
  method.controller = args.get("controller");
  method.policy = args.get("policy");
  method.corruption = args.get("corruption");
  method.map = map_mode == "known" ? planning::MapMode::Known : planning::MapMode::Unknown;
  method.fill_dead_beams = !args.has("raw-scan");
  method.margin = args.getDouble("margin", 0.0, planning::kMaxClearanceMargin);
  method.safety_filter = args.has("safety-filter");
  method.robot = args.get("robot");
  method.track_obstacles = !args.has("no-tracking");
  if (spacing || switch_radius) {
    planning::WaypointConfig w =
        compose::makeController(method, compose::prepareScene(first, method)).waypoints;
    if (spacing) w.spacing = *spacing;
    if (switch_radius) w.switch_radius = *switch_radius;
    method.waypoints = w;
  }
  return method;
}

Json navigateJson(const Args& args, const compose::MethodSpec& method,
                  const std::optional<compose::PolicyProvenance>& provenance,
                  const std::vector<compose::RunRow>& rows, const compose::RunSummary& summary) {
  Json list = Json::array();
  for (const auto& r : rows) list.push(rowJson(r));
  return Json::object()
      .set("controller", args.get("controller"))
      .set("policy", provenance ? Json::object()
                                      .set("file", provenance->file.string())
                                      .set("algorithm", provenance->algorithm)
                                      .set("sha256", provenance->sha256)
                                : Json())
      .set("planner", args.get("planner"))
      .set("map", args.get("map"))
      .set("corruption", args.get("corruption"))
      .set("raw_scan", args.has("raw-scan"))
      .set("robot", method.robot.empty() ? Json() : Json(method.robot))
      .set("safety_filter", method.safety_filter)
      .set("tracking", method.track_obstacles)
      .set("runs", list)
      .set("summary", summaryJson(summary));
}

}  // namespace

int runNavigate(int argc, char** argv) {
  Args args = navigateArgs();
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav navigate (--scene FILE | --barn DIR [--worlds test]) "
                 "[options]\n\nPlans on the robot's map, tracks the path's waypoints with the "
                 "local controller in the\nsimulator, and scores the executed trajectory with "
                 "FCL against the true world. Exit code 1 when a single run does not reach the "
                 "goal\ncollision-free (any run with --require-success), 2 on bad input.\n\n"
              << args.help();
    return 0;
  }
  if (args.has("barn") == args.has("scene"))
    throw UsageError("give exactly one of --scene or --barn");
  args.requireOutputFolders({"png", "trajectory"});
  const long runs = args.getInt("runs", 1, kMaxNavigationRuns);
  const std::uint64_t seed = args.getSeed("seed");
  const auto jobs = static_cast<std::size_t>(
      args.getInt("jobs", 1, static_cast<long>(compose::kMaxNavigationJobs)));
  const std::vector<RunScene> scenes = runScenes(args, runs, seed);
  const compose::MethodSpec method = navigateMethod(args, scenes.front().scene);
  method.validate();
  const std::optional<compose::PolicyProvenance> provenance = compose::policyProvenance(method);
  Progress progress("navigate", static_cast<long>(scenes.size()), "runs");
  long finished = 0;
  const std::vector<compose::RunRow> rows = compose::runNavigation(
      scenes, method,
      [&](std::size_t k, const Scene& scene, const planning::NavigationResult& result,
          const compose::RunRow& row) {
        if (k == 0 && args.has("png")) {
          bench::SceneCanvas canvas(scene);
          bench::drawRun(canvas, scene, result, row);
          canvas.writePng(args.get("png"));
        }
        if (k == 0 && args.has("trajectory"))
          world::saveTrajectoryCsv(args.get("trajectory"), result.trajectory, result.twists);
        if (scenes.size() > 1) progress.update(++finished);
      },
      jobs);
  if (scenes.size() > 1) progress.finish();
  const compose::RunSummary summary = compose::summarize(rows);
  if (args.has("json")) {
    std::cout << navigateJson(args, method, provenance, rows, summary).report() << '\n';
  } else {
    if (provenance)
      std::cout << "policy: " << provenance->file.string() << " ("
                << (provenance->algorithm.empty() ? "algorithm not recorded"
                                                  : provenance->algorithm)
                << ", sha256 " << provenance->sha256.substr(0, 16) << "...)\n";
    printRows(rows, summary);
    if (args.has("png")) std::cout << "picture: " << args.get("png") << '\n';
  }
  // Exit code 1: the runs happened but the task failed (docs/cli.md, exit codes).
  const bool any_failed = std::any_of(rows.begin(), rows.end(),
                                      [](const compose::RunRow& r) { return !r.score.success; });
  return any_failed && (rows.size() == 1 || args.has("require-success")) ? 1 : 0;
}

int runScore(int argc, char** argv) {
  Args args;
  args.option("scene", "scene YAML (the true world)")
      .option("trajectory", "CSV with columns t,x,y[,theta]")
      .option("reference", "reference (optimal) length in m (default: the scene's, else Theta*)")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav score --scene FILE --trajectory CSV [--json]\n\n"
                 "Scores any executed trajectory against the true scene with FCL: contact "
                 "events on the swept\nsegments, clearance, distance, time, goal reached, "
                 "navigation score, BARN score.\n\n"
              << args.help();
    return 0;
  }
  const Scene scene = world::loadScene(args.require("scene"));
  const auto trajectory = world::loadTrajectoryCsv(args.require("trajectory"));
  std::optional<double> reference;
  if (args.has("reference")) {
    reference = args.getPositive("reference", kMaxDistance);
  } else {
    reference = compose::referenceLength(scene);
  }
  compose::RunRow row;
  row.scene = scene.name;
  row.score = world::scoreTrajectory(scene, trajectory, reference, {}, {},
                                     compose::splReferenceLength(scene));
  if (args.has("json")) {
    std::cout << rowJson(row).report() << '\n';
  } else {
    printRows({row}, compose::summarize({row}));
  }
  return 0;
}

}  // namespace hybridnav::cli
