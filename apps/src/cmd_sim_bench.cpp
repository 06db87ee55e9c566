// `hybridnav sim-bench`: simulator steps per second with LiDAR, and the LiDAR against OctoMap's
// castRay on the same map.
#include <chrono>
#include <iostream>
#include <memory>
#include <variant>

#include "commands.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/mapping/lidar_bench.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/simulator.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

/// Steps/s of a full Simulator (kinematics, agents, sweep, scan, corruption) driven by a
/// seeded random wander; an episode that ends restarts with the next seed.
double benchSimulator(const world::Scene& scene, const std::string& corruption, long steps,
                      std::uint64_t seed) {
  world::Simulator sim(scene, {.corruption = corruption});
  core::Rng rng(seed);
  std::uint64_t episode = seed;
  sim.reset(episode);
  double w = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    if (k % 10 == 0) w = rng.uniform(-1.0, 1.0) * scene.robot.limits.w_max;
    if (sim.step({scene.robot.limits.v_max, w}).done) sim.reset(++episode);
  }
  return steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int runSimBench(int argc, char** argv) {
  Args args;
  args.option("scene", "scene YAML or bare map (default: a seeded sparse 20 x 20 m map at 0.05 m)")
      .option("beams", "beams per scan", "360")
      .option("range", "LiDAR max range (m)", "10")
      .option("steps", "simulator steps to time", "5000")
      .option("scans", "LiDAR scans to time", "5000")
      .option("corruption", "sensor corruption spec in the simulator",
              "sectors:k=3,width=20deg+noise:sigma=0.01")
      .option("seed", "seed of poses, map and commands", "1")
      .flag("no-octomap", "skip the OctoMap castRay reference")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav sim-bench [--scene FILE] [--beams 360] [--steps N] [--json]\n\n"
                 "Times LiDAR scans (exact grid traversal) and the same scans through\n"
                 "octomap::OcTree::castRay on the same map, and full simulator steps.\n"
                 "Single thread; progress and figures are this machine's.\n\n"
              << args.help();
    return 0;
  }
  const long beams = args.getInt("beams", 1, world::kMaxLidarBeams);
  const long steps = args.getInt("steps", 1, kMaxBenchIterations);
  const long scans = args.getInt("scans", 1, kMaxBenchIterations);
  const double range = args.getPositive("range", kMaxDistance);
  const std::uint64_t seed = args.getSeed("seed");

  world::Scene scene;
  if (args.has("scene")) {
    auto loaded = world::loadSceneOrMap(args.get("scene"));
    if (auto* s = std::get_if<world::Scene>(&loaded)) {
      scene = *s;
    } else {
      throw UsageError("--scene must be a scene YAML for the simulator benchmark (got a bare map)");
    }
  } else {
    scene.name = "bench-map";
    scene.grid = std::make_shared<world::OccupancyGrid>(mapping::makeBenchMap(seed));
    scene.start = {10.0, 10.0, 0.0};
    scene.goal = {1.0, 1.0, 0.0};
  }
  scene.lidar.beams = static_cast<int>(beams);
  scene.lidar.max_range = range;
  scene.validate();

  const mapping::LidarBenchResult lidar = mapping::benchLidar(
      *scene.grid, scene.lidar, static_cast<int>(scans), seed, !args.has("no-octomap"));
  const double sim_rate = benchSimulator(scene, args.get("corruption"), steps, seed);

  if (args.has("json")) {
    std::cout << Json::object()
                     .set("scene", scene.name)
                     .set("beams", lidar.beams)
                     .set("max_range", scene.lidar.max_range)
                     .set("mean_range", lidar.mean_range_m)
                     .set("lidar_scans_per_s", lidar.scans_per_s)
                     .set("octomap_scans_per_s", lidar.octomap_scans_per_s)
                     .set("ratio", lidar.ratio)
                     .set("sim_steps_per_s", sim_rate)
                     .report()
              << '\n';
    return 0;
  }
  Table t({"what", "rate", "unit"});
  t.add({"lidar (exact traversal)", fmt("%.0f", lidar.scans_per_s), "scans/s"});
  if (lidar.octomap_scans_per_s > 0.0) {
    t.add({"octomap castRay", fmt("%.0f", lidar.octomap_scans_per_s), "scans/s"});
    t.add({"ratio", fmt("%.1f", lidar.ratio), "x"});
  }
  t.add({"simulator step", fmt("%.0f", sim_rate), "steps/s"});
  std::cout << "scene " << scene.name << ", " << lidar.beams << " beams, max range "
            << scene.lidar.max_range << " m, mean range " << fmt("%.2f", lidar.mean_range_m)
            << " m, one thread\n";
  t.print();
  return 0;
}

}  // namespace hybridnav::cli
