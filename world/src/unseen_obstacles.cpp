// Obstacles the map does not hold, placed on the route of one run.
#include "hybridnav/world/unseen_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {
namespace {

/// The shortest 4-connected route of free cells of `fit` from a to b (cell centres), empty
/// when there is none.
std::vector<Vec2> route(const OccupancyGrid& fit, Vec2 a, Vec2 b) {
  const auto ca = fit.cellAt(a), cb = fit.cellAt(b);
  if (!ca || !cb || !fit.isFree(ca->i, ca->j) || !fit.isFree(cb->i, cb->j)) return {};
  std::vector<std::int64_t> parent(fit.cells().size(), -1);
  const std::size_t start = fit.index(ca->i, ca->j), goal = fit.index(cb->i, cb->j);
  std::deque<std::size_t> open{start};
  parent[start] = static_cast<std::int64_t>(start);
  const int di[] = {1, -1, 0, 0}, dj[] = {0, 0, 1, -1};
  while (!open.empty() && parent[goal] < 0) {
    const std::size_t k = open.front();
    open.pop_front();
    const int i = static_cast<int>(k % static_cast<std::size_t>(fit.width()));
    const int j = static_cast<int>(k / static_cast<std::size_t>(fit.width()));
    for (int d = 0; d < 4; ++d) {
      const int ni = i + di[d], nj = j + dj[d];
      if (!fit.isFree(ni, nj)) continue;
      const std::size_t n = fit.index(ni, nj);
      if (parent[n] >= 0) continue;
      parent[n] = static_cast<std::int64_t>(k);
      open.push_back(n);
    }
  }
  if (parent[goal] < 0) return {};
  std::vector<Vec2> out;
  for (std::size_t k = goal;; k = static_cast<std::size_t>(parent[k])) {
    const int i = static_cast<int>(k % static_cast<std::size_t>(fit.width()));
    const int j = static_cast<int>(k / static_cast<std::size_t>(fit.width()));
    out.push_back(fit.cellCenter(i, j));
    if (k == start) break;
  }
  std::reverse(out.begin(), out.end());
  return out;
}

/// Distance from p to the shape's boundary set (0 inside).
double distanceTo(const Shape& shape, Vec2 p) {
  if (const auto* c = std::get_if<Circle>(&shape))
    return std::max(0.0, distance(p, c->center) - c->radius);
  const Box& b = std::get<Box>(shape);
  const Vec2 d = p - b.center;
  const double cs = std::cos(b.yaw), sn = std::sin(b.yaw);
  const Vec2 local{cs * d.x + sn * d.y, -sn * d.x + cs * d.y};
  const double ex = std::max(0.0, std::abs(local.x) - b.half_extents.x);
  const double ey = std::max(0.0, std::abs(local.y) - b.half_extents.y);
  return std::hypot(ex, ey);
}

}  // namespace

void UnseenObstaclesConfig::validate(const std::string& where) const {
  auto fail = [&](const std::string& field, const std::string& must, double v) {
    throw core::InputError(where + "." + field + " must be " + must + ", got " + std::to_string(v));
  };
  if (count < 0 || count > kMaxUnseenObstacles)
    fail("count", "in [0, " + std::to_string(kMaxUnseenObstacles) + "]", count);
  if (!(min_size > 0.0 && min_size <= 2.0 * kMaxRobotRadius))
    fail("min_size", "in (0, " + std::to_string(2.0 * kMaxRobotRadius) + "] m", min_size);
  if (!(max_size >= min_size && max_size <= 2.0 * kMaxRobotRadius))
    fail("max_size", "in [min_size, " + std::to_string(2.0 * kMaxRobotRadius) + "] m", max_size);
  if (!(box_fraction >= 0.0 && box_fraction <= 1.0))
    fail("box_fraction", "in [0, 1]", box_fraction);
  if (!(max_offset >= 0.0 && max_offset <= kMaxRobotRadius))
    fail("max_offset", "in [0, " + std::to_string(kMaxRobotRadius) + "] m", max_offset);
  if (!(keep_out >= 0.0 && keep_out <= 1e3)) fail("keep_out", "in [0, 1000] m", keep_out);
}

OccupancyGrid withShapes(const OccupancyGrid& grid, const std::vector<Shape>& shapes) {
  OccupancyGrid out = grid;
  const double half_diagonal = 0.5 * std::sqrt(2.0) * grid.resolution();
  for (const Shape& s : shapes) {
    Vec2 c{};
    double reach = 0.0;
    if (const auto* circle = std::get_if<Circle>(&s)) {
      c = circle->center;
      reach = circle->radius;
    } else {
      const Box& b = std::get<Box>(s);
      c = b.center;
      reach = std::hypot(b.half_extents.x, b.half_extents.y);
    }
    const CellIndex lo = grid.cellAtUnchecked({c.x - reach, c.y - reach});
    const CellIndex hi = grid.cellAtUnchecked({c.x + reach, c.y + reach});
    for (int j = std::max(lo.j, 0); j <= std::min(hi.j, grid.height() - 1); ++j)
      for (int i = std::max(lo.i, 0); i <= std::min(hi.i, grid.width() - 1); ++i)
        if (distanceTo(s, grid.cellCenter(i, j)) <= half_diagonal)
          out.set(i, j, CellState::Occupied);
  }
  return out;
}

std::vector<Shape> placeUnseenObstacles(const Scene& scene, const UnseenObstaclesConfig& config,
                                        std::uint64_t seed) {
  config.validate();
  if (!scene.grid) throw core::InputError("unseen_obstacles: the scene has no grid");
  const double radius = scene.robot.footprint.boundingRadius();
  const Vec2 start = scene.start.position(), goal = scene.goal.position();
  OccupancyGrid world_grid = withShapes(*scene.grid, scene.shapes);
  const std::vector<Vec2> path = route(inflate(world_grid, radius), start, goal);
  std::vector<Shape> placed;
  if (path.empty() || config.count == 0) return placed;
  // The stretch of the route far enough from start and goal.
  std::vector<Vec2> candidates;
  for (const Vec2& p : path)
    if (distance(p, start) >= config.keep_out && distance(p, goal) >= config.keep_out)
      candidates.push_back(p);
  if (candidates.empty()) return placed;
  core::Rng rng(seed);
  // A few draws per obstacle: one that would cut start from goal is drawn again elsewhere.
  const int attempts = 8 * config.count;
  for (int a = 0; a < attempts && static_cast<int>(placed.size()) < config.count; ++a) {
    const Vec2 on = candidates[rng.uniformIndex(candidates.size())];
    const double angle = rng.uniform(-kPi, kPi);
    const double offset = rng.uniform(0.0, config.max_offset);
    const Vec2 centre{on.x + offset * std::cos(angle), on.y + offset * std::sin(angle)};
    const double size = rng.uniform(config.min_size, config.max_size);
    Shape shape;
    if (rng.uniform() < config.box_fraction)
      shape = Box{
          centre, {0.5 * size, 0.5 * rng.uniform(config.min_size, size)}, rng.uniform(-kPi, kPi)};
    else
      shape = Circle{centre, 0.5 * size};
    // Never on the robot at the start nor on the goal, whatever keep_out says.
    if (distanceTo(shape, start) <= radius + 0.05 || distanceTo(shape, goal) <= radius + 0.05)
      continue;
    OccupancyGrid trial = withShapes(world_grid, {shape});
    if (!connected(trial, start, goal, radius)) continue;
    world_grid = std::move(trial);
    placed.push_back(shape);
  }
  return placed;
}

}  // namespace hybridnav::world
