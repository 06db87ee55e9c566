#include "hybridnav/bench/navigation_runs.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/world/collision.hpp"

namespace hybridnav::bench {
namespace {

constexpr std::size_t kMaxCachedWorlds = 4096;  // the cache starts over beyond this
constexpr int kTightenPasses = 8;               // passes of tighten()
constexpr int kBisections = 10;                 // bisection steps per vertex move

/// FNV-1a over the bytes of the world's grid, start, goal and robot radius.
std::uint64_t worldKey(const world::Scene& scene, double radius) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  auto mixValue = [&](auto v) { mix(&v, sizeof v); };
  const world::OccupancyGrid& g = *scene.grid;
  mixValue(g.width());
  mixValue(g.height());
  mixValue(g.resolution());
  mixValue(g.origin().x);
  mixValue(g.origin().y);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) mixValue(static_cast<std::uint8_t>(g.at(i, j)));
  for (double v : {scene.start.x, scene.start.y, scene.goal.x, scene.goal.y, radius}) mixValue(v);
  return h;
}

/// Shortens a path while every segment stays free for `world`'s footprint: each pass halves the
/// longer segments, slides every interior vertex toward its neighbours' chord as far as both of
/// its segments stay free (bisection; the length falls monotonically along that move), and drops
/// the vertices whose neighbours see each other. Around an obstacle corner the result approaches
/// the tangent-arc-tangent path of the exact shortest route.
std::vector<world::Vec2> tighten(std::vector<world::Vec2> p, const world::CollisionWorld& world,
                                 double min_segment) {
  auto free = [&](world::Vec2 a, world::Vec2 b) {
    return !world.sweep({a.x, a.y, 0.0}, {b.x, b.y, 0.0}).has_value();
  };
  for (int pass = 0; pass < kTightenPasses && p.size() > 2; ++pass) {
    std::vector<world::Vec2> split{p.front()};
    for (std::size_t k = 1; k < p.size(); ++k) {
      if (world::distance(p[k - 1], p[k]) > 2.0 * min_segment)
        split.push_back(0.5 * (p[k - 1] + p[k]));
      split.push_back(p[k]);
    }
    p = std::move(split);
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      const world::Vec2 u = p[k - 1], v = p[k], w = p[k + 1];
      const world::Vec2 d = w - u;
      const double l2 = d.x * d.x + d.y * d.y;
      const double t =
          l2 > 0.0 ? std::clamp(((v.x - u.x) * d.x + (v.y - u.y) * d.y) / l2, 0.0, 1.0) : 0.0;
      const world::Vec2 q = u + t * d;
      double good = 0.0, bad = 1.0;
      if (free(u, q) && free(q, w)) {
        good = 1.0;
      } else {
        for (int b = 0; b < kBisections; ++b) {
          const double mid = 0.5 * (good + bad);
          const world::Vec2 m = v + mid * (q - v);
          (free(u, m) && free(m, w) ? good : bad) = mid;
        }
      }
      p[k] = v + good * (q - v);
    }
    std::vector<world::Vec2> kept{p.front()};
    for (std::size_t k = 1; k + 1 < p.size(); ++k)
      if (!free(kept.back(), p[k + 1])) kept.push_back(p[k]);
    kept.push_back(p.back());
    p = std::move(kept);
  }
  return p;
}

}  // namespace

std::optional<double> shortestPathLength(const world::Scene& scene) {
  if (!scene.grid) return std::nullopt;
  const double radius = scene.robot.footprint.boundingRadius();
  const std::uint64_t key = worldKey(scene, radius);
  static std::mutex mutex;
  static std::map<std::uint64_t, std::optional<double>> cache;
  {
    const std::lock_guard lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  planning::GridPlanner theta(scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar});
  planning::PlanRequest request;
  request.time_limit = 30.0;
  request.robot_radius = radius;
  const planning::PlanResult r = theta.plan(scene.start, scene.goal, request);
  std::optional<double> length;
  if (r.solved()) {
    world::Footprint disc;
    disc.radius = radius;
    const world::CollisionWorld world(*scene.grid, scene.shapes, disc);
    std::vector<world::Vec2> points;
    for (const auto& pose : r.path) points.push_back(pose.position());
    points = tighten(std::move(points), world, scene.grid->resolution());
    double l = 0.0;
    for (std::size_t k = 1; k < points.size(); ++k) l += world::distance(points[k - 1], points[k]);
    length = l;
  }
  const std::lock_guard lock(mutex);
  if (cache.size() >= kMaxCachedWorlds) cache.clear();
  cache.emplace(key, length);
  return length;
}

std::optional<double> splReferenceLength(const world::Scene& scene) {
  const std::optional<double> shortest = shortestPathLength(scene);
  if (!shortest) return std::nullopt;
  return std::max(0.0, *shortest - scene.goal_tolerance);
}

std::optional<double> referenceLength(const world::Scene& scene) {
  if (scene.reference_length) return scene.reference_length;
  return shortestPathLength(scene);
}

RunRow scoreRun(int run, const world::Scene& scene, const planning::NavigationResult& result,
                std::optional<double> reference, const world::ScoreConfig& config) {
  RunRow row;
  row.run = run;
  row.scene = scene.name;
  row.score = world::scoreTrajectory(scene, result.trajectory, reference, config,
                                     result.agent_tracks, splReferenceLength(scene));
  row.replans = result.replans;
  row.wall_time_s = result.wall_time_s;
  return row;
}

RunSummary summarize(const std::vector<RunRow>& rows) {
  RunSummary s;
  s.runs = static_cast<int>(rows.size());
  if (rows.empty()) return s;
  double steps = 0.0;
  for (const RunRow& r : rows) {
    const world::TrajectoryScore& t = r.score;
    s.success_rate += t.success;
    s.collision_rate += t.collisions > 0;
    s.timeout_rate += !t.goal_reached;
    s.collisions_per_run += t.collisions;
    s.mean_navigation_score += t.navigation_score;
    s.mean_barn_score_k2 += t.barn_score_k2;
    s.mean_barn_score_k4 += t.barn_score_k4;
    s.mean_spl += t.spl;
    s.mean_distance += t.distance;
    s.mean_time += t.time;
    s.mean_wall_time_s += r.wall_time_s;
    s.filter_interventions_per_run += r.filter_interventions;
    steps += r.steps;
  }
  s.filter_step_fraction = steps > 0 ? s.filter_interventions_per_run / steps : 0.0;
  const double n = static_cast<double>(rows.size());
  for (double* v :
       {&s.success_rate, &s.collision_rate, &s.timeout_rate, &s.collisions_per_run,
        &s.mean_navigation_score, &s.mean_barn_score_k2, &s.mean_barn_score_k4, &s.mean_spl,
        &s.mean_distance, &s.mean_time, &s.mean_wall_time_s, &s.filter_interventions_per_run})
    *v /= n;
  return s;
}

namespace {

/// The driven trajectory, coloured by the applied forward speed.
void drawDriven(SceneCanvas& canvas, const world::Scene& scene,
                const planning::NavigationResult& result) {
  std::vector<world::Pose2D> poses;
  std::vector<double> speeds;
  for (std::size_t k = 0; k < result.trajectory.size(); ++k) {
    poses.push_back(result.trajectory[k].pose);
    speeds.push_back(k < result.twists.size() ? result.twists[k].v : 0.0);
  }
  canvas.drawTrajectory(poses, speeds, scene.robot.limits.v_max);
}

/// Whether any kept scan has a damaged (zero) beam.
bool anyDeadBeam(const planning::NavigationResult& result) {
  for (const auto& snap : result.scans)
    for (float r : snap.ranges)
      if (r == 0.0f) return true;
  return false;
}

/// The keys every run picture carries: what each mark means, a scale bar and the speed bar.
void drawKeys(SceneCanvas& canvas, const world::Scene& scene,
              const planning::NavigationResult& result, std::vector<LegendEntry> entries,
              bool contacts) {
  using Mark = LegendEntry::Mark;
  if (!result.scans.empty()) entries.push_back({"LiDAR hits", {0.9, 0.4, 0.0}, Mark::Dot});
  if (anyDeadBeam(result)) entries.push_back({"dead beams", {0.85, 0.0, 0.85}, Mark::Line});
  if (contacts) entries.push_back({"collision", {0.9, 0.0, 0.0}, Mark::Cross});
  entries.push_back({"driven, coloured by speed", {0.0, 1.0, 0.0}, Mark::Line});
  canvas.drawLegend(entries);
  canvas.drawScaleBar();
  canvas.drawSpeedColourBar(scene.robot.limits.v_max);
}

}  // namespace

void drawRun(SceneCanvas& canvas, const world::Scene& scene,
             const planning::NavigationResult& result, const RunRow& row) {
  canvas.drawMap();
  // Agents' tracks (thin) and final positions.
  if (!result.agent_tracks.empty() && !result.agent_tracks.front().empty()) {
    const std::size_t n = result.agent_tracks.front().size();
    for (std::size_t a = 0; a < n; ++a) {
      std::vector<world::Vec2> track;
      for (const auto& sample : result.agent_tracks)
        if (a < sample.size()) track.push_back(sample[a].position);
      canvas.drawPolyline(track, {0.3, 0.45, 0.9, 0.5}, 1.0);
    }
    canvas.drawAgents(result.agent_tracks.back(), {0.2, 0.4, 0.9, 0.8});
  }
  for (const auto& snap : result.scans) canvas.drawScan(snap.pose, scene.lidar, snap.ranges);
  std::vector<world::Vec2> path;
  for (const auto& p : result.path) path.push_back(p.position());
  canvas.drawPolyline(path, {0.1, 0.3, 0.9}, 1.5);
  std::vector<world::Vec2> waypoints;
  for (const auto& p : result.waypoints) waypoints.push_back(p.position());
  canvas.drawPoints(waypoints, {0.1, 0.3, 0.9}, 2.0);
  drawDriven(canvas, scene, result);
  canvas.drawStartGoal();
  if (!result.trajectory.empty())
    canvas.drawRobot(result.trajectory.back().pose, scene.robot.footprint, {0.2, 0.2, 0.2});
  canvas.drawMarkers(row.score.contacts, {0.9, 0.0, 0.0});
  std::vector<LegendEntry> entries{{"start", {0.1, 0.65, 0.2}, LegendEntry::Mark::Patch},
                                   {"goal (tolerance)", {0.85, 0.1, 0.1}, LegendEntry::Mark::Ring},
                                   {"global path", {0.1, 0.3, 0.9}, LegendEntry::Mark::Line},
                                   {"waypoints", {0.1, 0.3, 0.9}, LegendEntry::Mark::Dot}};
  if (!result.agent_tracks.empty() && !result.agent_tracks.front().empty())
    entries.push_back({"people / agents", {0.2, 0.4, 0.9, 0.8}, LegendEntry::Mark::Patch});
  drawKeys(canvas, scene, result, entries, !row.score.contacts.empty());
  char caption[200];
  std::snprintf(caption, sizeof caption,
                "%s  run %d  %s  %.1f m  %.1f s  %d collisions  score %.0f", scene.name.c_str(),
                row.run, row.score.goal_reached ? "goal" : "no goal", row.score.distance,
                row.score.time, row.score.collisions, row.score.navigation_score);
  canvas.drawCaption(caption);
}

void drawExploration(SceneCanvas& canvas, const world::Scene& scene,
                     const planning::ExplorationResult& result,
                     std::span<const world::Vec2> contacts) {
  const planning::NavigationResult& nav = result.navigation;
  canvas.drawGrid(result.map ? result.map->grid() : *scene.grid);
  for (const auto& snap : nav.scans) canvas.drawScan(snap.pose, scene.lidar, snap.ranges);
  drawDriven(canvas, scene, nav);
  std::vector<world::Vec2> goals;
  for (const auto& leg : result.legs) goals.push_back(leg.goal);
  canvas.drawPoints(goals, {0.1, 0.3, 0.9}, 4.0);
  if (!nav.trajectory.empty()) {
    canvas.drawRobot(nav.trajectory.front().pose, scene.robot.footprint, {0.1, 0.65, 0.2});
    canvas.drawRobot(nav.trajectory.back().pose, scene.robot.footprint, {0.2, 0.2, 0.2});
  }
  canvas.drawMarkers(contacts, {0.9, 0.0, 0.0});
  drawKeys(canvas, scene, nav,
           {{"start", {0.1, 0.65, 0.2}, LegendEntry::Mark::Patch},
            {"frontier goals", {0.1, 0.3, 0.9}, LegendEntry::Mark::Dot},
            {"unknown", {0.71, 0.71, 0.71}, LegendEntry::Mark::Patch}},
           !contacts.empty());
  char caption[200];
  std::snprintf(caption, sizeof caption, "%s  explored %.1f %%  %zu goals  %.1f s  %s",
                scene.name.c_str(), 100.0 * result.explored_fraction, result.legs.size(),
                nav.trajectory.empty() ? 0.0 : nav.trajectory.back().t,
                result.complete ? "no reachable frontier left" : "stopped early");
  canvas.drawCaption(caption);
}

}  // namespace hybridnav::bench
