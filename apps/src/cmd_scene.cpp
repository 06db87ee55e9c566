// `hybridnav scene` and `hybridnav render`: look at a scene or a bare map.
#include <filesystem>
#include <iostream>
#include <optional>
#include <variant>

#include "commands.hpp"
#include "hybridnav/bench/canvas.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/map_files.hpp"
#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/lidar.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

using world::OccupancyGrid;
using world::Scene;

Json gridJson(const OccupancyGrid& g) {
  const world::CellCounts n = g.counts();
  const double total = static_cast<double>(g.cells().size());
  return Json::object()
      .set("width", g.width())
      .set("height", g.height())
      .set("resolution", g.resolution())
      .set("origin", Json::array().push(g.origin().x).push(g.origin().y))
      .set("size_m",
           Json::array().push(g.width() * g.resolution()).push(g.height() * g.resolution()))
      .set("free", n.free)
      .set("occupied", n.occupied)
      .set("unknown", n.unknown)
      .set("free_fraction", n.free / total);
}

void printGrid(const OccupancyGrid& g) {
  const world::CellCounts n = g.counts();
  std::cout << "grid        " << g.width() << " x " << g.height() << " cells at " << g.resolution()
            << " m ("
            << fmt("%.2f x %.2f m", g.width() * g.resolution(), g.height() * g.resolution())
            << "), origin " << fmt("(%.3f, %.3f)", g.origin().x, g.origin().y) << '\n'
            << "cells       free " << n.free << ", occupied " << n.occupied << ", unknown "
            << n.unknown << fmt("  (free fraction %.3f)", n.free / double(g.cells().size()))
            << '\n';
}

Json poseJson(const world::Pose2D& p) {
  return Json::array().push(p.x).push(p.y).push(p.theta);
}

int describeScene(const Scene& s, bool json) {
  const world::CollisionWorld collision(*s.grid, s.shapes, s.robot.footprint);
  const double start_clearance = collision.clearance(s.start);
  const double goal_clearance = collision.clearance(s.goal);
  const bool connected = world::connected(*s.grid, s.start.position(), s.goal.position(),
                                          s.robot.footprint.boundingRadius());
  const double straight = distance(s.start.position(), s.goal.position());
  if (json) {
    Json out = Json::object()
                   .set("name", s.name)
                   .set("grid", gridJson(*s.grid))
                   .set("free", s.grid->counts().free)
                   .set("occupied", s.grid->counts().occupied)
                   .set("unknown", s.grid->counts().unknown)
                   .set("shapes", s.shapes.size())
                   .set("agents", s.agents.size())
                   .set("robot_radius", s.robot.footprint.boundingRadius())
                   .set("lidar_beams", s.lidar.beams)
                   .set("lidar_max_range", s.lidar.max_range)
                   .set("start", poseJson(s.start))
                   .set("goal", poseJson(s.goal))
                   .set("start_clearance", start_clearance)
                   .set("goal_clearance", goal_clearance)
                   .set("straight_distance", straight)
                   .set("connected", connected)
                   .set("collision_boxes", collision.obstacleCount());
    if (s.reference_length) out.set("reference_length", *s.reference_length);
    std::cout << out.report() << '\n';
    return 0;
  }
  std::cout << "scene       " << s.name << '\n';
  printGrid(*s.grid);
  std::cout << "obstacles   " << s.shapes.size() << " shapes, " << collision.obstacleCount()
            << " collision boxes after merging cells\n"
            << "agents      " << s.agents.size() << '\n'
            << "robot       bounding radius " << s.robot.footprint.boundingRadius() << " m, v_max "
            << s.robot.limits.v_max << " m/s, w_max " << s.robot.limits.w_max << " rad/s\n"
            << "lidar       " << s.lidar.beams << " beams, fov "
            << fmt("%.0f", s.lidar.fov * 180.0 / world::kPi) << " deg, range " << s.lidar.min_range
            << "-" << s.lidar.max_range << " m\n"
            << "start       " << fmt("(%.3f, %.3f, %.3f)", s.start.x, s.start.y, s.start.theta)
            << fmt("  clearance %.3f m", start_clearance) << '\n'
            << "goal        " << fmt("(%.3f, %.3f, %.3f)", s.goal.x, s.goal.y, s.goal.theta)
            << fmt("  clearance %.3f m", goal_clearance) << '\n'
            << "route       " << fmt("straight-line %.3f m", straight)
            << (connected ? ", start and goal connected" : ", start and goal NOT connected");
  if (s.reference_length) std::cout << fmt(", reference length %.3f m", *s.reference_length);
  std::cout << '\n';
  return 0;
}

}  // namespace

int runScene(int argc, char** argv) {
  Args args;
  args.option("scene",
              "scene YAML, or a bare map: map_server yaml, MovingAI .map, BARN .npy, OctoMap .bt")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav scene --scene FILE [--json]\n\n"
                 "Summary of a scene (size, free fraction, obstacles, agents, start/goal\n"
                 "clearance) or of a bare map (size, resolution, free/occupied/unknown cells).\n\n"
              << args.help();
    return 0;
  }
  const auto loaded = mapping::loadSceneOrMapFile(args.require("scene"));
  if (const auto* scene = std::get_if<Scene>(&loaded))
    return describeScene(*scene, args.has("json"));
  const auto& grid = std::get<OccupancyGrid>(loaded);
  if (args.has("json")) {
    std::cout << gridJson(grid).report() << '\n';
  } else {
    printGrid(grid);
  }
  return 0;
}

int runRender(int argc, char** argv) {
  Args args;
  args.option("scene", "scene YAML or bare map")
      .option("png", "output PNG")
      .option("svg", "output SVG")
      .option("corruption",
              "sensor corruption spec applied to the drawn scan, e.g. "
              "sectors:k=3,width=20deg")
      .option("seed", "seed of the corruption draw", "0")
      .option("scale", "pixels per metre", "40")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  args.requireOutputFolders({"png", "svg"});
  if (args.has("help")) {
    std::cout
        << "usage: hybridnav render --scene FILE --png OUT [--svg OUT] [--corruption SPEC]\n\n"
           "Top-down picture of a scene: map, shapes, agents, start and goal, and one\n"
           "LiDAR scan from the start (damaged beams drawn in magenta).\n\n"
        << args.help();
    return 0;
  }
  if (!args.has("png") && !args.has("svg")) throw UsageError("give --png OUT and/or --svg OUT");
  const double scale = args.getPositive("scale", kMaxScale);
  const std::uint64_t seed = args.getSeed("seed");
  const auto loaded = mapping::loadSceneOrMapFile(args.require("scene"));
  Scene scene;
  if (const auto* s = std::get_if<Scene>(&loaded)) {
    scene = *s;
  } else {
    scene.name = std::filesystem::path(args.get("scene")).filename().string();
    scene.grid = std::make_shared<OccupancyGrid>(std::get<OccupancyGrid>(loaded));
  }
  auto corruption = world::Corruption::parse(args.get("corruption"));
  bench::SceneCanvas canvas(scene, scale);
  canvas.drawMap();
  const bool full_scene = std::holds_alternative<Scene>(loaded);
  if (full_scene) {
    std::vector<world::AgentState> agents;
    for (const auto& a : scene.agents) agents.push_back({a.position, a.velocity, a.radius});
    const world::Lidar lidar(scene.lidar, scene.grid, scene.shapes);
    std::vector<float> ranges = lidar.scan(scene.start, agents);
    corruption.reset(seed);
    corruption.apply(ranges, scene.lidar);
    canvas.drawScan(scene.start, scene.lidar, ranges);
    canvas.drawAgents(agents, {0.2, 0.4, 0.9, 0.8});
    canvas.drawStartGoal();
  }
  canvas.drawCaption(scene.name);
  if (args.has("png")) canvas.writePng(args.get("png"));
  if (args.has("svg")) canvas.writeSvg(args.get("svg"));
  std::cout << "wrote";
  if (args.has("png")) std::cout << ' ' << args.get("png");
  if (args.has("svg")) std::cout << ' ' << args.get("svg");
  std::cout << " (" << canvas.widthPx() << " x " << canvas.heightPx() << " px)\n";
  return 0;
}

}  // namespace hybridnav::cli
