// `hybridnav explore`: frontier exploration of a scene whose map the robot does not know.
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "hybridnav/bench/run_pictures.hpp"
#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/compose/navigation_runs.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/explorer.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {

namespace {

Args exploreArgs() {
  Args args;
  args.option("scene", "scene YAML (its map is the truth the robot discovers)")
      .option("controller", "local controller: " + joinedControllerNames(),
              compose::MethodSpec{}.controller)
      .option("policy",
              std::string("trained policy (safetensors) for the td3 controllers (default ") +
                  compose::kShippedPolicy + ")")
      .option("planner", "global planner on the belief (unknown space free)",
              compose::MethodSpec{}.planner)
      .option("corruption", "sensor corruption spec, e.g. sectors:fraction=25%,k=2")
      .option("time-limit", "simulated seconds (default: the scene's time_limit)")
      .option("seed", "seed of the run", "1")
      .option("out", "write the OctoMap belief here (.bt)")
      .option("map-out",
              "write the belief as a map_server map too: PREFIX.yaml and PREFIX.pgm (trinary, "
              "as map_saver writes it)")
      .option("png", "picture of the belief, trajectory and frontier goals")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  return args;
}

Json exploreJson(const Args& args, const world::Scene& scene, const compose::ExplorationRun& run,
                 const std::optional<world::MapServerFiles>& map_files) {
  const planning::ExplorationResult& r = run.result;
  const world::TrajectoryScore& score = run.score;
  const world::CellCounts known = r.map->grid().counts();
  Json legs = Json::array();
  for (const auto& leg : r.legs)
    legs.push(Json::object()
                  .set("goal", Json::array().push(leg.goal.x).push(leg.goal.y))
                  .set("target", Json::array().push(leg.target.x).push(leg.target.y))
                  .set("frontier_cells", static_cast<long>(leg.frontier_cells))
                  .set("route_length", leg.path_distance)
                  .set("outcome", planning::legOutcomeName(leg.outcome))
                  .set("end_time", leg.end_time));
  return Json::object()
      .set("scene", scene.name)
      .set("controller", args.get("controller"))
      .set("planner", args.get("planner"))
      .set("corruption", args.get("corruption"))
      .set("legs", legs)
      .set("complete", r.complete)
      .set("explored_fraction", r.explored_fraction)
      .set("free_cells", static_cast<long>(known.free))
      .set("occupied_cells", static_cast<long>(known.occupied))
      .set("unknown_cells", static_cast<long>(known.unknown))
      .set("distance", score.distance)
      .set("time", score.time)
      .set("collisions", score.collisions)
      .set("wall_time_s", r.navigation.wall_time_s)
      .set("map_yaml", map_files ? Json(map_files->yaml.string()) : Json());
}

void printExploration(const Args& args, const compose::ExplorationRun& run,
                      const std::optional<world::MapServerFiles>& map_files) {
  const planning::ExplorationResult& r = run.result;
  const world::TrajectoryScore& score = run.score;
  Table t({"leg", "goal", "frontier cells", "route", "outcome", "time"});
  for (std::size_t k = 0; k < r.legs.size(); ++k) {
    const auto& leg = r.legs[k];
    t.add({std::to_string(k + 1), fmt("(%.2f, %.2f)", leg.goal.x, leg.goal.y),
           std::to_string(leg.frontier_cells), fmt("%.2f m", leg.path_distance),
           planning::legOutcomeName(leg.outcome), fmt("%.1f s", leg.end_time)});
  }
  t.print();
  std::cout << fmt(
      "\nexplored %.1f %% of the free space in %.1f s (%zu goals, %s), %.1f m driven, "
      "%d collisions, %.2f s wall\n",
      100.0 * r.explored_fraction, score.time, r.legs.size(),
      r.complete ? "no reachable frontier left" : "stopped early", score.distance, score.collisions,
      r.navigation.wall_time_s);
  if (args.has("out")) std::cout << "map: " << args.get("out") << '\n';
  if (map_files)
    std::cout << "map_server map: " << map_files->yaml.string() << ", " << map_files->pgm.string()
              << '\n';
  if (args.has("png")) std::cout << "picture: " << args.get("png") << '\n';
}

}  // namespace

int runExplore(int argc, char** argv) {
  Args args = exploreArgs();
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout
        << "usage: hybridnav explore --scene FILE [--out MAP.bt] [--map-out PREFIX] [--png OUT] "
           "[options]\n\n"
           "Maps the scene while driving: the robot knows nothing at the start, goes to "
           "the nearest\nfrontier of the OctoMap it builds from its LiDAR, and stops when "
           "no reachable frontier is\nleft. Prints each frontier leg and the explored "
           "fraction of the true free space. Both map files read back wherever a map is\n"
           "read (scene, plan --map, navigate --map).\n\n"
        << args.help();
    return 0;
  }
  args.requireOutputFolders({"out", "png", "map-out"});
  const bool has_time_limit = args.has("time-limit");
  const double time_limit =
      has_time_limit ? args.getPositive("time-limit", world::kMaxSceneTimeLimit) : 0.0;
  const std::uint64_t seed = args.getSeed("seed");
  world::Scene scene = world::loadScene(args.require("scene"));
  if (has_time_limit) scene.time_limit = time_limit;
  compose::MethodSpec method;
  method.controller = args.get("controller");
  method.policy = args.get("policy");
  method.corruption = args.get("corruption");
  method.planner = args.get("planner");
  removeStaleTemporaries(args, {"out", "png"});
  std::optional<world::MapServerFiles> map_files;
  if (args.has("map-out")) {
    map_files = world::mapServerFiles(args.get("map-out"));
    core::removeStaleTemporaries(map_files->yaml);
    core::removeStaleTemporaries(map_files->pgm);
  }
  const compose::ExplorationRun run = compose::runExploration(scene, method, seed);
  const planning::ExplorationResult& r = run.result;
  const world::TrajectoryScore& score = run.score;
  if (args.has("out")) r.map->save(args.get("out"));
  if (map_files) world::saveMapServer(r.map->grid(), args.get("map-out"));
  if (args.has("png")) {
    bench::SceneCanvas canvas(scene);
    bench::drawExploration(canvas, scene, r, score.contacts);
    canvas.writePng(args.get("png"));
  }
  if (args.has("json"))
    std::cout << exploreJson(args, scene, run, map_files).report() << '\n';
  else
    printExploration(args, run, map_files);
  return 0;
}

}  // namespace hybridnav::cli
