// `hybridnav plan` (one query, printed and drawn) and `hybridnav plan-bench` (planners x
// scenarios on MovingAI or BARN, with OMPL-format results).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "hybridnav/bench/canvas.hpp"
#include "hybridnav/bench/ompl_results.hpp"
#include "hybridnav/bench/plan_benchmark.hpp"
#include "hybridnav/bench/plan_mpi.hpp"
#include "hybridnav/bench/plan_plots.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/buffers/mpi_rollouts.hpp"
#include "hybridnav/mapping/map_files.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

std::vector<std::string> splitList(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    out.push_back(text.substr(start, comma - start));
    if (out.back().empty())
      throw UsageError("option --" + option + ": empty item in " + core::quote(text));
    start = comma + 1;
  }
  return out;
}

/// Parses "x,y" or "x,y,yaw" (finite numbers, nothing else).
world::Pose2D parsePose(const std::string& text, const std::string& option) {
  const auto bad = [&]() {
    return UsageError("option --" + option + ": expected x,y[,yaw] with finite numbers, got " +
                      core::quote(text));
  };
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const char* first = text.data() + start;
    const char* last = text.data() + comma;
    if (first < last && *first == '+') ++first;
    double x = 0.0;
    const auto [end, ec] = std::from_chars(first, last, x);
    if (first == last || ec != std::errc() || end != last || !std::isfinite(x)) throw bad();
    v.push_back(x);
    start = comma + 1;
  }
  if (v.size() != 2 && v.size() != 3) throw bad();
  return {v[0], v[1], v.size() == 3 ? world::wrapAngle(v[2]) : 0.0};
}

std::string joinedPlannerNames() {
  std::string s;
  for (const auto& n : planning::plannerNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

Json numberOrNull(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

std::string percent(double fraction) {
  return std::isfinite(fraction) ? fmt("%.1f %%", 100.0 * fraction) : "-";
}

std::string ratioText(double r) {
  return std::isfinite(r) ? fmt("%.4f", r) : "-";
}

std::string millis(double s) {
  return std::isfinite(s) ? fmt("%.2f ms", 1e3 * s) : "-";
}

Json summaryJson(const bench::PlannerSummary& s, std::size_t invalid) {
  Json statuses = Json::object();
  const auto& all = bench::allPlanStatuses();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (s.status_counts[k])
      statuses.set(std::string(planning::toString(all[k])), s.status_counts[k]);
  return Json::object()
      .set("planner", s.planner)
      .set("runs", s.runs)
      .set("successes", s.successes)
      .set("success_rate", numberOrNull(s.success_rate))
      .set("median_time_s", numberOrNull(s.median_time_s))
      .set("p95_time_s", numberOrNull(s.p95_time_s))
      .set("median_ratio", numberOrNull(s.median_ratio))
      .set("worst_ratio", numberOrNull(s.worst_ratio))
      .set("below_one", numberOrNull(s.below_one))
      .set("at_most_one", numberOrNull(s.at_most_one))
      .set("statuses", statuses)
      .set("invalid_paths", invalid);
}

/// One row per (planner, scenario) query, planner-major as in the database.
Json queryRows(const bench::PlanBenchResult& result) {
  Json rows = Json::array();
  for (const auto& r : result.runs)
    rows.push(Json::object()
                  .set("scenario", result.scenarios[r.scenario].id)
                  .set("planner", result.config.planners[r.planner])
                  .set("status", std::string(planning::toString(r.status)))
                  .set("time", r.time_s)
                  .set("length", r.length ? numberOrNull(*r.length) : Json(nullptr))
                  .set("ratio", r.ratio ? numberOrNull(*r.ratio) : Json(nullptr))
                  .set("valid", r.valid)
                  .set("success", r.success));
  return rows;
}

constexpr const char* kPlanBenchUsage =
    "usage: hybridnav plan-bench --movingai MAP [--scen SCEN] [--buckets A-B] [--limit N]\n"
    "                            [--sample spread|top] [options]\n"
    "       hybridnav plan-bench --barn DIR [--worlds test|all|N,M,A-B] [--radius 0.25] "
    "[options]\n\n"
    "Runs every planner once on every scenario and checks each path against the true world.\n"
    "MovingAI: point robot in cell units (resolution 1, radius 0), scenario (x, y) at the\n"
    "centre of cell (x, H-1-y), reference = the .scen optimal_length; the path must not cross\n"
    "a blocked cell. BARN: the 0.05 m rasterised grid for planning, the exact cylinders and\n"
    "walls for the swept check, reference = the world's L; test = worlds with index % 6 == 0.\n"
    "Success = an exact or approximate status and a collision-free path from start to goal.\n"
    "Times are summarised over all runs, length ratios over successes; median and p95 are\n"
    "linearly interpolated quantiles (numpy's default). --limit keeps N scenarios after the\n"
    "bucket filter: spread = evenly through the file (every bucket keeps its share), top =\n"
    "the last N (highest buckets). --db writes an OMPL benchmark database (Planner Arena),\n"
    "--log OMPL's benchmark log; both are replaced atomically. --png draws box plots of the\n"
    "length ratio and solve time per planner and success bars (BARN: and a per-world strip).\n"
    "--jobs N runs the queries on N threads; under mpirun -n K the scenarios are shared out\n"
    "over the K ranks and rank 0 writes everything. Each query's seed comes from --seed and\n"
    "its scenario alone, so the rows are the same for any --jobs and any K (times aside).\n"
    "OMPL planners share one process-wide seed generator: their queries run one at a time\n"
    "within a process (grid and other concurrent planners run in parallel).\n\n";

}  // namespace

namespace {

Args planBenchArgs() {
  Args args;
  args.option("movingai", "MovingAI .map file")
      .option("scen", "MovingAI .scen file (default: MAP.scen)")
      .option("buckets", "MovingAI bucket filter: A-B, A-, -B or A")
      .option("limit", "keep at most N MovingAI scenarios")
      .option("sample", "which scenarios --limit keeps: spread or top", "spread")
      .option("barn", "BARN data folder (grid_files/, path_files/)")
      .option("worlds", "BARN worlds: test, all or N,M,A-B", "test")
      .option("radius", "BARN robot radius (m)", "0.25")
      .option("planners", "comma-separated planner names", "astar,thetastar")
      .option("time-limit", "wall-clock cap of each query (s); a query that hits it is time_cap",
              "1")
      .option("iterations",
              "work budget of each sampling query (planner iterations; 0: the planner's default "
              "for the time limit)",
              "0")
      .option("margin", "clearance margin beyond the radius (m)", "0")
      .option("seed", "seed of sampling-based planners", "1")
      .option("jobs", "threads running queries (per MPI rank)", "1")
      .option("db", "write an OMPL benchmark database (SQLite)")
      .option("log", "write an OMPL benchmark log")
      .option("png", "draw box plots and success bars (BARN: and a per-world strip) to this PNG")
      .flag("json", "print one JSON object")
      .flag("quiet", "no progress on stderr")
      .flag("help", "show this help");
  return args;
}

/// The scenarios of --movingai (with --scen, --buckets, --limit, --sample) or --barn (with
/// --worlds, --radius).
bench::ScenarioSet planBenchScenarios(const Args& args, bool movingai) {
  bench::ScenarioSet set;
  if (movingai) {
    bench::MovingAiSelection sel;
    if (args.has("buckets"))
      sel.buckets = bench::parseBucketRange(args.get("buckets"), "--buckets");
    if (args.has("limit"))
      sel.limit = static_cast<std::size_t>(args.getInt("limit", 1, kMaxScenarios));
    const std::string sample = args.get("sample");
    if (sample != "spread" && sample != "top")
      throw UsageError("option --sample: expected spread or top, got " + core::quote(sample));
    sel.sampling = sample == "top" ? bench::Sampling::Top : bench::Sampling::Spread;
    const std::string map = args.get("movingai");
    set =
        bench::loadMovingAiScenarios(map, args.has("scen") ? args.get("scen") : map + ".scen", sel);
  } else {
    const auto worlds = bench::parseBarnWorlds(args.get("worlds"), "--worlds");
    set = bench::loadBarnScenarios(args.get("barn"), worlds,
                                   args.getPositive("radius", planning::kMaxPlanRadius));
  }

  return set;
}

Json planBenchJson(const bench::PlanBenchResult& result, const bench::PlanBenchConfig& config,
                   const std::vector<std::size_t>& invalid, int ranks, const Args& args) {
  Json planners = Json::array();
  for (std::size_t p = 0; p < result.summaries.size(); ++p)
    planners.push(summaryJson(result.summaries[p], invalid[p]));
  Json out = Json::object()
                 .set("experiment", result.experiment)
                 .set("scenarios", result.scenarios.size())
                 .set("robot_radius", result.robot_radius)
                 .set("time_limit", config.time_limit)
                 .set("total_time_s", result.total_time_s)
                 .set("jobs", config.jobs)
                 .set("ranks", ranks)
                 .set("planners", planners)
                 .set("queries", queryRows(result));
  if (args.has("db")) out.set("db", args.get("db"));
  if (args.has("log")) out.set("log", args.get("log"));
  if (args.has("png")) out.set("png", args.get("png"));
  return out;
}

void printPlanBench(const bench::PlanBenchResult& result, const bench::PlanBenchConfig& config,
                    const std::vector<std::size_t>& invalid, int ranks, bool movingai,
                    const Args& args) {
  std::cout << "experiment " << result.experiment << ": " << result.scenarios.size()
            << " scenarios x " << config.planners.size() << " planners, time limit "
            << fmt("%g", config.time_limit) << " s, robot radius " << fmt("%g", result.robot_radius)
            << (movingai ? " (cells)" : " m") << ", " << fmt("%.1f", result.total_time_s) << " s"
            << (config.jobs > 1 ? fmt(", %zu threads", config.jobs) : std::string())
            << (ranks > 1 ? fmt(" x %d MPI ranks", ranks) : std::string()) << '\n';
  Table t({"planner", "runs", "success", "median time", "p95 time", "median ratio", "worst ratio",
           "< 1.00x", "<= 1.00x"});
  for (const auto& s : result.summaries)
    t.add({s.planner, std::to_string(s.runs), percent(s.success_rate), millis(s.median_time_s),
           millis(s.p95_time_s), ratioText(s.median_ratio), ratioText(s.worst_ratio),
           percent(s.below_one), percent(s.at_most_one)});
  t.print();
  const auto& all = bench::allPlanStatuses();
  for (std::size_t p = 0; p < result.summaries.size(); ++p) {
    const auto& s = result.summaries[p];
    if (s.successes == s.runs) continue;
    std::string line = s.planner + " failures:";
    for (std::size_t k = 1; k < all.size(); ++k)
      if (s.status_counts[k])
        line += fmt(" %zu ", s.status_counts[k]) + std::string(planning::toString(all[k]));
    if (invalid[p]) line += fmt(" %zu invalid paths", invalid[p]);
    std::cout << line << '\n';
  }
  if (args.has("db")) std::cout << "wrote " << args.get("db") << " (OMPL benchmark database)\n";
  if (args.has("log")) std::cout << "wrote " << args.get("log") << " (OMPL benchmark log)\n";
  if (args.has("png")) std::cout << "wrote " << args.get("png") << " (box plots, success)\n";
}

}  // namespace

int runPlanBench(int argc, char** argv) {
  Args args = planBenchArgs();
  args.parse(argc, argv, 1);
  args.requireOutputFolders({"db", "log", "png"});
  if (args.has("help")) {
    std::cout << kPlanBenchUsage << args.help() << "\nplanners: " << joinedPlannerNames() << '\n';
    return 0;
  }
  if (args.has("movingai") == args.has("barn"))
    throw UsageError("give exactly one of --movingai MAP and --barn DIR");
  const bool movingai = args.has("movingai");
  for (const char* o : {"scen", "buckets", "limit", "sample"})
    if (!movingai && args.has(o))
      throw UsageError(std::string("option --") + o + " needs --movingai");
  for (const char* o : {"worlds", "radius"})
    if (movingai && args.has(o)) throw UsageError(std::string("option --") + o + " needs --barn");

  bench::PlanBenchConfig config;
  config.planners = splitList(args.get("planners"), "planners");
  config.time_limit = args.getPositive("time-limit", planning::kMaxPlanTimeLimit);
  config.iterations = static_cast<std::uint64_t>(
      args.getInt("iterations", 0, static_cast<long>(planning::kMaxPlanIterations)));
  config.clearance_margin = args.getDouble("margin", 0.0, planning::kMaxClearanceMargin);
  config.seed = static_cast<std::uint32_t>(args.getSeed("seed"));
  config.jobs =
      static_cast<std::size_t>(args.getInt("jobs", 1, static_cast<long>(bench::kMaxPlanBenchJobs)));
  config.validate();

  const bench::ScenarioSet set = planBenchScenarios(args, movingai);

  // Under mpirun every rank loads the same set; rank 0 alone writes and prints.
  const int launched = bench::mpiLaunchSize();
  std::optional<learning::MpiSession> session;
  if (launched > 1) session.emplace(nullptr, nullptr);
  const int ranks = session ? session->size() : 1;
  if (!session || session->rank() == 0) removeStaleTemporaries(args, {"db", "log", "png"});
  Progress progress("plan-bench", 0, "queries");
  const bool quiet = args.has("quiet");
  const auto report = [&](std::size_t d, std::size_t t) {
    if (quiet) return;
    progress.update(static_cast<long>(d), static_cast<long>(t));
    if (d == t) progress.finish();
  };
  std::optional<bench::PlanBenchResult> gathered;
  if (session)
    gathered = bench::runPlanBenchmarkMpi(set, config, report);
  else
    gathered = bench::runPlanBenchmark(set, config, report);
  if (!gathered) return 0;  // a rank other than 0: its runs went to rank 0
  const bench::PlanBenchResult& result = *gathered;
  if (args.has("db")) bench::writeOmplDatabase(result, args.get("db"));
  if (args.has("log")) bench::writeOmplLog(result, args.get("log"));
  if (args.has("png")) bench::writePlanBenchPicture(result, args.get("png"), !movingai);

  std::vector<std::size_t> invalid(config.planners.size(), 0);
  for (const auto& r : result.runs)
    if (r.length && !r.valid) ++invalid[r.planner];

  if (args.has("json"))
    std::cout << planBenchJson(result, config, invalid, ranks, args).report() << '\n';
  else
    printPlanBench(result, config, invalid, ranks, movingai, args);
  return 0;
}

namespace {

Args planArgs() {
  Args args;
  args.option("scene", "scene YAML (start and goal from it unless given)")
      .option("map", "bare map: map_server yaml, MovingAI .map, BARN .npy or OctoMap .bt")
      .option("barn", "BARN data folder: plan on world --world with its start, goal and L")
      .option("world", "BARN world index (with --barn)", "0")
      .option("start", "start x,y[,yaw] (m, rad)")
      .option("goal", "goal x,y[,yaw] (m, rad)")
      .option("planner", "planner name (astar and thetastar for the grid searches)",
              planning::kDefaultPlanner)
      .option("radius", "robot radius (m; default: the scene robot's bounding radius, 0 on a map)")
      .option("margin", "clearance margin beyond the radius (m)", "0")
      .option("time-limit", "wall-clock cap of the query (s); hitting it gives status time_cap",
              "1")
      .option("iterations",
              "work budget of a sampling planner (iterations; 0: the planner's default for the "
              "time limit)",
              "0")
      .option("seed", "seed of sampling-based planners", "1")
      .option("png", "draw map, path, start and goal to this PNG")
      .option("scale", "pixels per metre of the PNG", "40")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  return args;
}

/// The scene a plan query runs on: --scene, --map (with --start and --goal) or --barn, with
/// --start / --goal replacing the scene's own; `from_scene` when it came with a robot.
struct PlanInput {
  world::Scene scene;
  bool from_scene = false;
};

PlanInput planInput(const Args& args) {
  if (int(args.has("scene")) + int(args.has("map")) + int(args.has("barn")) != 1)
    throw UsageError("give exactly one of --scene, --map and --barn");
  if (args.has("world") && !args.has("barn")) throw UsageError("option --world needs --barn");
  const std::optional<world::Pose2D> start =
      args.has("start") ? std::optional(parsePose(args.get("start"), "start")) : std::nullopt;
  const std::optional<world::Pose2D> goal =
      args.has("goal") ? std::optional(parsePose(args.get("goal"), "goal")) : std::nullopt;
  PlanInput in;
  const std::string file = args.has("scene") ? args.get("scene")
                           : args.has("map") ? args.get("map")
                                             : args.get("barn");
  if (args.has("barn")) {
    const long index = args.getInt("world", 0, world::kBarnWorlds - 1);
    in.scene = world::loadBarnScene(file, static_cast<int>(index));
    in.from_scene = true;
  } else if (args.has("scene")) {
    auto loaded = mapping::loadSceneOrMapFile(file);
    if (auto* s = std::get_if<world::Scene>(&loaded)) {
      in.scene = std::move(*s);
      in.from_scene = true;
    } else {
      in.scene.grid =
          std::make_shared<world::OccupancyGrid>(std::get<world::OccupancyGrid>(loaded));
    }
  } else {
    in.scene.grid = std::make_shared<world::OccupancyGrid>(mapping::loadMapFile(file));
  }
  if (!in.from_scene) {
    in.scene.name = std::filesystem::path(file).filename().string();
    if (!start || !goal)
      throw UsageError("a bare map needs --start x,y[,yaw] and --goal x,y[,yaw]");
  }
  if (start) in.scene.start = *start;
  if (goal) in.scene.goal = *goal;
  return in;
}

/// What one query gave, checked against the scene.
struct PlanOutcome {
  std::string planner;
  planning::PlanResult result;
  double radius = 0.0;
  bool valid = false;
  double length = 0.0;
};

void drawPlan(const std::string& png, double scale, const world::Scene& scene,
              const PlanOutcome& o) {
  std::vector<world::Vec2> points;
  for (const auto& p : o.result.path) points.push_back(p.position());
  bench::SceneCanvas canvas(scene, scale);
  canvas.drawMap();
  if (!points.empty()) {
    canvas.drawPolyline(points, {0.1, 0.3, 0.9}, 2.5);
    canvas.drawPoints(points, {0.1, 0.3, 0.9}, 3.0);
  }
  canvas.drawStartGoal();
  if (o.radius > 0.0)
    canvas.drawRobot(scene.start, {world::Footprint::Kind::Circle, o.radius}, {0.1, 0.6, 0.1});
  canvas.drawCaption(scene.name + ": " + o.planner + " " +
                     std::string(planning::toString(o.result.status)) +
                     (o.result.path.empty() ? "" : fmt(", %.3f m", o.length)));
  canvas.writePng(png);
}

Json planJson(const world::Scene& scene, const PlanOutcome& o, const Args& args) {
  const planning::PlanResult& result = o.result;
  Json path = Json::array();
  for (const auto& p : result.path) path.push(Json::array().push(p.x).push(p.y).push(p.theta));
  Json out =
      Json::object()
          .set("scene", scene.name)
          .set("planner", o.planner)
          .set("status", std::string(planning::toString(result.status)))
          .set("solved", result.solved())
          .set("valid", o.valid)
          .set("length", result.path.empty() ? Json(nullptr) : Json(o.length))
          .set("cost", result.path.empty() ? Json(nullptr) : Json(result.cost))
          .set("time_s", result.solve_time_s)
          .set("waypoints", result.path.size())
          .set("robot_radius", o.radius)
          .set("start",
               Json::array().push(scene.start.x).push(scene.start.y).push(scene.start.theta))
          .set("goal", Json::array().push(scene.goal.x).push(scene.goal.y).push(scene.goal.theta));
  if (scene.reference_length) out.set("reference_length", *scene.reference_length);
  if (args.has("png")) out.set("png", args.get("png"));
  out.set("path", path);
  return out;
}

void printPlan(const world::Scene& scene, const PlanOutcome& o, const Args& args) {
  const planning::PlanResult& result = o.result;
  std::cout << "scene      " << scene.name << '\n'
            << "planner    " << o.planner << '\n'
            << "status     " << planning::toString(result.status) << '\n';
  if (!result.path.empty()) {
    std::cout << "length     " << fmt("%.4f m", o.length);
    if (scene.reference_length)
      std::cout << fmt(" (reference %.4f m, ratio %.4f)", *scene.reference_length,
                       o.length / *scene.reference_length);
    std::cout << '\n';
  }
  std::cout << "time       " << fmt("%.3f ms", 1e3 * result.solve_time_s) << '\n'
            << "waypoints  " << result.path.size() << '\n'
            << "valid      "
            << (result.path.empty() ? "no path"
                : o.valid           ? fmt("yes: collision-free for radius %g m", o.radius)
                                    : fmt("NO: collides for radius %g m", o.radius))
            << '\n';
  if (args.has("png")) std::cout << "wrote      " << args.get("png") << '\n';
}

}  // namespace

int runPlan(int argc, char** argv) {
  Args args = planArgs();
  args.parse(argc, argv, 1);
  args.requireOutputFolders({"png"});
  if (args.has("help")) {
    std::cout << "usage: hybridnav plan (--scene FILE | --map FILE --start x,y[,yaw] --goal "
                 "x,y[,yaw] | --barn DIR --world N)\n"
                 "                      [--planner NAME] [--radius R] [--margin M] "
                 "[--time-limit S] [--iterations N] [--png OUT] [--json]\n\n"
                 "One planning query: status, length, time and waypoints, the path checked\n"
                 "against the scene (grid and shapes) for the radius, and a picture. Exit code "
                 "1 when no\npath is found or the path collides, 2 on bad input.\n\n"
              << args.help() << "\nplanners: " << joinedPlannerNames() << '\n';
    return 0;
  }
  const PlanInput in = planInput(args);
  const world::Scene& scene = in.scene;
  planning::PlanRequest request;
  request.clearance_margin = args.getDouble("margin", 0.0, planning::kMaxClearanceMargin);
  request.time_limit = args.getPositive("time-limit", planning::kMaxPlanTimeLimit);
  request.iterations = static_cast<std::uint64_t>(
      args.getInt("iterations", 0, static_cast<long>(planning::kMaxPlanIterations)));
  const double scale = args.getPositive("scale", kMaxScale);
  request.robot_radius = args.has("radius")
                             ? args.getDouble("radius", 0.0, planning::kMaxPlanRadius)
                         : in.from_scene ? scene.robot.footprint.boundingRadius()
                                         : 0.0;
  planning::PlannerOptions options;
  options.seed = static_cast<std::uint32_t>(args.getSeed("seed"));
  auto planner = planning::makePlanner(args.get("planner"), scene.grid, options);

  PlanOutcome o;
  o.planner = planner->name();
  o.radius = request.robot_radius;
  o.result = planner->plan(scene.start, scene.goal, request);
  const bench::PathCheck check =
      o.radius == 0.0 && scene.shapes.empty()
          ? bench::pointOnGridCheck(scene.grid)
          : bench::sweptFootprintCheck(bench::truthWorld(*scene.grid, scene.shapes, o.radius,
                                                         /*shapes_only=*/args.has("barn")));
  o.valid = !o.result.path.empty() && check(o.result.path);
  o.length = planning::pathLength(o.result.path);
  if (args.has("png")) drawPlan(args.get("png"), scale, scene, o);
  if (args.has("json"))
    std::cout << planJson(scene, o, args).report() << '\n';
  else
    printPlan(scene, o, args);
  // Exit code 1: the planner ran but found no path, or none the robot fits through.
  return o.result.solved() && o.valid ? 0 : 1;
}

}  // namespace hybridnav::cli
