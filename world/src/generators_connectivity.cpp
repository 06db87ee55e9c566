// Disc configuration space of an occupancy grid: inflation, clearance, connectivity.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "generators_internal.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/distance_transform.hpp"
#include "hybridnav/world/generators.hpp"

namespace hybridnav::world {
namespace {

// Distances equal to the radius up to rounding count as clear (a touching disc is valid).
constexpr double kTouchTolerance = 1e-9;

void requireRadius(double radius, const char* function) {
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw core::InputError(std::string(function) + ": radius must be finite and >= 0, got " +
                           std::to_string(radius));
}

bool blocks(CellState s, bool unknown_is_free) {
  return s == CellState::Occupied || (s == CellState::Unknown && !unknown_is_free);
}

}  // namespace

OccupancyGrid inflate(const OccupancyGrid& grid, double radius, bool unknown_is_free) {
  requireRadius(radius, "inflate");
  const int w = grid.width(), h = grid.height();
  if (w == 0 || h == 0) return grid;
  const double rc = radius / grid.resolution() - kTouchTolerance;
  std::vector<std::uint8_t> blocked(grid.cells().size(), 0);
  for (std::size_t k = 0; k < blocked.size(); ++k)
    blocked[k] = blocks(grid.cells()[k], unknown_is_free) ? 1 : 0;
  const std::vector<std::uint8_t> near = cellsNearBlocked(blocked, w, h, rc);
  OccupancyGrid out(w, h, grid.resolution(), grid.origin(), CellState::Free);
  for (int j = 0; j < h; ++j) {
    const bool near_y_edge = j + 0.5 < rc || h - j - 0.5 < rc;
    for (int i = 0; i < w; ++i) {
      const bool near_edge = near_y_edge || i + 0.5 < rc || w - i - 0.5 < rc;
      if (near_edge || near[grid.index(i, j)]) out.set(i, j, CellState::Occupied);
    }
  }
  return out;
}

double clearance(const OccupancyGrid& grid, Vec2 p, double max_distance, bool unknown_is_free) {
  requireRadius(max_distance, "clearance");
  const std::optional<CellIndex> c = grid.cellAt(p);
  if (!c || blocks(grid.at(*c), unknown_is_free)) return 0.0;
  const double res = grid.resolution();
  const Vec2 o = grid.origin(), top = grid.maxCorner();
  double best = std::min({max_distance, p.x - o.x, top.x - p.x, p.y - o.y, top.y - p.y});
  const int reach = static_cast<int>(std::ceil(best / res)) + 1;
  for (int j = c->j - reach; j <= c->j + reach; ++j) {
    for (int i = c->i - reach; i <= c->i + reach; ++i) {
      if (!grid.inBounds(i, j) || !blocks(grid.at(i, j), unknown_is_free)) continue;
      const double x0 = o.x + i * res, y0 = o.y + j * res;
      const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + res)});
      const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + res)});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return std::max(best, 0.0);
}

bool connected(const OccupancyGrid& grid, Vec2 a, Vec2 b, double robot_radius,
               bool unknown_is_free) {
  requireRadius(robot_radius, "connected");
  const std::optional<CellIndex> ca = grid.cellAt(a), cb = grid.cellAt(b);
  if (!ca || !cb) return false;
  const OccupancyGrid space = inflate(grid, robot_radius, unknown_is_free);
  if (!space.isFree(ca->i, ca->j) || !space.isFree(cb->i, cb->j)) return false;
  std::vector<std::uint8_t> seen(space.cells().size(), 0);
  std::deque<CellIndex> queue{*ca};
  seen[space.index(ca->i, ca->j)] = 1;
  constexpr int kDi[4] = {1, -1, 0, 0}, kDj[4] = {0, 0, 1, -1};
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    if (c == *cb) return true;
    for (int k = 0; k < 4; ++k) {
      const int ni = c.i + kDi[k], nj = c.j + kDj[k];
      if (!space.isFree(ni, nj) || seen[space.index(ni, nj)]) continue;
      seen[space.index(ni, nj)] = 1;
      queue.push_back({ni, nj});
    }
  }
  return false;
}

namespace detail {

std::vector<int> labelComponents(const OccupancyGrid& traversable) {
  std::vector<int> label(traversable.cells().size(), -1);
  std::vector<CellIndex> stack;
  int next = 0;
  constexpr int kDi[4] = {1, -1, 0, 0}, kDj[4] = {0, 0, 1, -1};
  for (int j = 0; j < traversable.height(); ++j) {
    for (int i = 0; i < traversable.width(); ++i) {
      if (!traversable.isFree(i, j) || label[traversable.index(i, j)] >= 0) continue;
      label[traversable.index(i, j)] = next;
      stack.push_back({i, j});
      while (!stack.empty()) {
        const CellIndex c = stack.back();
        stack.pop_back();
        for (int k = 0; k < 4; ++k) {
          const int ni = c.i + kDi[k], nj = c.j + kDj[k];
          if (!traversable.isFree(ni, nj) || label[traversable.index(ni, nj)] >= 0) continue;
          label[traversable.index(ni, nj)] = next;
          stack.push_back({ni, nj});
        }
      }
      ++next;
    }
  }
  return label;
}

}  // namespace detail
}  // namespace hybridnav::world
