#pragma once

// The pedestrians' view of the static world (private to agent_system.cpp and
// agent_terrain.cpp): a clearance field and reachable regions for goals and routes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include "hybridnav/world/agent_system.hpp"

namespace hybridnav::world {

/// Clearance field and reachable regions of the static world, for pedestrian goals and routes.
struct AgentSystem::Terrain {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  int width = 0;
  int height = 0;
  double res = 1.0;
  Vec2 origin{};
  std::vector<std::uint8_t> blocked;  ///< not free, or touched by a static shape
  std::vector<int> site;              ///< nearest blocked cell (-1 when there is none)
  std::vector<double> clearance;      ///< cell centre to blocked cells and grid border (m)

  /// Cells whose clearance is at least `threshold`, labelled by connected component.
  struct Region {
    double threshold = 0.0;
    std::vector<int> label;  ///< -1 outside the region
  };
  std::vector<Region> regions;
  std::vector<std::vector<int>> goal_sets;  ///< candidate goal cells
  std::vector<int> region_of;               ///< per agent (-1 unless a pedestrian)
  std::vector<int> label_of;                ///< per agent: component of its start (-1 none)
  std::vector<int> goal_set_of;             ///< per agent (-1 none)

  Terrain(const OccupancyGrid& grid, const std::vector<Shape>& shapes,
          const std::vector<AgentSpec>& agents, const AgentSystemConfig& config);

  std::size_t cells() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  /// Marks the cells a static shape touches (its signed distance below half a cell diagonal).
  void blockShape(const Shape& s);
  /// site and clearance of every cell from `blocked`.
  void computeClearance();
  /// The region of cells with at least `threshold` clearance (labelled once, then reused).
  int regionFor(double threshold);
  /// The component of `region` nearest to `position` through unblocked cells (-1 none).
  int startLabel(const Region& region, Vec2 position) const;

  bool inBounds(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  int index(int i, int j) const { return j * width + i; }
  Vec2 centre(int c) const {
    return {origin.x + (c % width + 0.5) * res, origin.y + (c / width + 0.5) * res};
  }
  int cellOf(Vec2 p) const {
    const int i = std::clamp(static_cast<int>(std::floor((p.x - origin.x) / res)), 0, width - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y - origin.y) / res)), 0, height - 1);
    return index(i, j);
  }

  /// 8-connected neighbours of c inside `inside`, without cutting corners.
  template <typename Inside, typename Visit>
  void forNeighbours(int c, const Inside& inside, const Visit& visit) const {
    const int i = c % width, j = c / width;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ni = i + di, nj = j + dj;
        if (!inBounds(ni, nj) || !inside(index(ni, nj))) continue;
        if (di != 0 && dj != 0 && (!inside(index(i + di, j)) || !inside(index(i, j + dj))))
          continue;
        visit(index(ni, nj), di != 0 && dj != 0);
      }
    }
  }

  /// The cell of component `label` nearest to c (breadth first over unblocked cells), or -1.
  int nearestInComponent(int c, const Region& region, int label) const {
    if (region.label[c] == label) return c;
    std::vector<std::uint8_t> seen(blocked.size(), 0);
    std::queue<int> open;
    open.push(c);
    seen[c] = 1;
    while (!open.empty()) {
      const int u = open.front();
      open.pop();
      if (region.label[u] == label) return u;
      forNeighbours(
          u, [&](int n) { return !blocked[n] || region.label[n] == label; },
          [&](int n, bool) {
            if (!seen[n]) {
              seen[n] = 1;
              open.push(n);
            }
          });
    }
    return -1;
  }

  /// Nearest point of a blocked cell or of the grid border (m).
  Vec2 nearestObstacle(Vec2 p) const {
    const double x0 = origin.x, y0 = origin.y, x1 = x0 + width * res, y1 = y0 + height * res;
    Vec2 best{x0, p.y};
    double best_d = p.x - x0;
    auto offer = [&](Vec2 q) {
      const double d = distance(p, q);
      if (d < best_d) best = q, best_d = d;
    };
    offer({x1, p.y});
    offer({p.x, y0});
    offer({p.x, y1});
    const int s = site[cellOf(p)];
    if (s >= 0) {
      const double lx = origin.x + (s % width) * res, ly = origin.y + (s / width) * res;
      offer({std::clamp(p.x, lx, lx + res), std::clamp(p.y, ly, ly + res)});
    }
    return best;
  }

  /// Cell centres of an A* route (octile costs, no corner cutting) from `from` to `to` inside
  /// one component, ending with `to` itself.
  std::vector<Vec2> route(int region_index, int label, Vec2 from, Vec2 to) const {
    const Region& region = regions[static_cast<std::size_t>(region_index)];
    const int start = nearestInComponent(cellOf(from), region, label);
    const int goal = nearestInComponent(cellOf(to), region, label);
    if (start < 0 || goal < 0) return {to};
    const std::size_t n = blocked.size();
    std::vector<double> g(n, kInf);
    std::vector<int> parent(n, -1);
    std::vector<std::uint8_t> closed(n, 0);
    const int gi = goal % width, gj = goal / width;
    auto heuristic = [&](int c) {
      const double dx = std::abs(c % width - gi), dy = std::abs(c / width - gj);
      return res * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
    };
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    g[start] = 0.0;
    open.push({heuristic(start), start});
    while (!open.empty()) {
      const int u = open.top().second;
      open.pop();
      if (closed[u]) continue;
      closed[u] = 1;
      if (u == goal) break;
      forNeighbours(
          u, [&](int c) { return region.label[c] == label; },
          [&](int c, bool diagonal) {
            const double cost = g[u] + (diagonal ? std::sqrt(2.0) : 1.0) * res;
            if (cost < g[c]) {
              g[c] = cost;
              parent[c] = u;
              open.push({cost + heuristic(c), c});
            }
          });
    }
    if (!closed[goal]) return {to};
    std::vector<int> cells;
    for (int c = goal; c >= 0; c = parent[c]) cells.push_back(c);
    std::reverse(cells.begin(), cells.end());
    // String pulling: keep a cell only where the straight line from the previous kept one
    // would leave the region, so the route is a few corners rather than a staircase.
    auto inRegion = [&](Vec2 q) { return region.label[cellOf(q)] == label; };
    std::vector<Vec2> path{centre(cells.front())};
    for (std::size_t a = 0; a + 1 < cells.size();) {
      std::size_t k = a + 1;
      while (k + 1 < cells.size() && segmentClear(centre(cells[a]), centre(cells[k + 1]), inRegion))
        ++k;
      path.push_back(centre(cells[k]));
      a = k;
    }
    if (!(path.back() == to)) path.push_back(to);
    return path;
  }

  /// True when every point of segment a-b (sampled at half a cell) satisfies `ok`.
  template <typename Ok>
  bool segmentClear(Vec2 a, Vec2 b, const Ok& ok) const {
    const int samples = std::max(1, static_cast<int>(std::ceil(2.0 * distance(a, b) / res)));
    for (int m = 0; m <= samples; ++m)
      if (!ok(a + (static_cast<double>(m) / samples) * (b - a))) return false;
    return true;
  }

  /// True when the straight line a-b crosses no blocked cell and stays on the map.
  bool lineOfSight(Vec2 a, Vec2 b) const {
    return segmentClear(a, b, [&](Vec2 q) {
      const double fx = (q.x - origin.x) / res, fy = (q.y - origin.y) / res;
      return fx >= 0.0 && fy >= 0.0 && fx < width && fy < height && !blocked[cellOf(q)];
    });
  }
};

}  // namespace hybridnav::world
