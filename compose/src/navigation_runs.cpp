#include "hybridnav/compose/navigation_runs.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/world/collision.hpp"

namespace hybridnav::compose {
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

}  // namespace hybridnav::compose
