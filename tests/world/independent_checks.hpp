// Reference implementations for world tests, written independently of the library's code
// paths (brute-force scans, a summed-area table and union-find instead of stamped kernels
// and breadth-first search).
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::test {

using world::OccupancyGrid;
using world::Vec2;

// Distance from p to the nearest occupied cell square or the grid edge, by scanning every cell.
inline double bruteClearance(const OccupancyGrid& g, Vec2 p) {
  const Vec2 lo = g.origin(), hi = g.maxCorner();
  double best = std::min({p.x - lo.x, hi.x - p.x, p.y - lo.y, hi.y - p.y});
  const double res = g.resolution();
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) {
      if (g.isFree(i, j)) continue;
      const double x0 = lo.x + i * res, y0 = lo.y + j * res;
      const double qx = std::clamp(p.x, x0, x0 + res), qy = std::clamp(p.y, y0, y0 + res);
      best = std::min(best, std::hypot(p.x - qx, p.y - qy));
    }
  }
  return best;
}

// Cells whose centre keeps a disc of radius r clear of every non-free cell and of the edge;
// a summed-area table skips windows without obstacles.
inline std::vector<char> bruteTraversable(const OccupancyGrid& g, double r) {
  const int w = g.width(), h = g.height();
  const double res = g.resolution();
  std::vector<int> sum(static_cast<std::size_t>((w + 1) * (h + 1)), 0);
  auto s = [&](int i, int j) -> int& { return sum[static_cast<std::size_t>(j * (w + 1) + i)]; };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      s(i + 1, j + 1) = (g.isFree(i, j) ? 0 : 1) + s(i, j + 1) + s(i + 1, j) - s(i, j);
  const int reach = static_cast<int>(std::ceil(r / res)) + 1;
  std::vector<char> ok(static_cast<std::size_t>(w * h), 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      if (!g.isFree(i, j)) continue;
      const Vec2 c = g.cellCenter(i, j);
      const Vec2 lo = g.origin(), hi = g.maxCorner();
      if (std::min({c.x - lo.x, hi.x - c.x, c.y - lo.y, hi.y - c.y}) < r - 1e-9) continue;
      const int i0 = std::max(0, i - reach), i1 = std::min(w, i + reach + 1);
      const int j0 = std::max(0, j - reach), j1 = std::min(h, j + reach + 1);
      bool clear = s(i1, j1) - s(i0, j1) - s(i1, j0) + s(i0, j0) == 0;
      if (!clear) {
        clear = true;
        for (int l = j0; l < j1 && clear; ++l) {
          for (int k = i0; k < i1 && clear; ++k) {
            if (g.isFree(k, l)) continue;
            const double x0 = lo.x + k * res, y0 = lo.y + l * res;
            const double qx = std::clamp(c.x, x0, x0 + res), qy = std::clamp(c.y, y0, y0 + res);
            clear = std::hypot(c.x - qx, c.y - qy) >= r - 1e-9;
          }
        }
      }
      ok[static_cast<std::size_t>(j * w + i)] = clear;
    }
  }
  return ok;
}

// The disc inflation of world::inflate as a stamped kernel (its implementation before the
// distance transform): every blocking cell stamps the cells whose centre is closer than
// radius / resolution - 1e-9 cells to its square; cells that near the grid edge block too.
inline OccupancyGrid kernelInflate(const OccupancyGrid& g, double radius, bool unknown_is_free) {
  const int w = g.width(), h = g.height();
  const double rc = radius / g.resolution() - 1e-9;
  const int reach = static_cast<int>(std::ceil(rc + 0.5));
  auto blocking = [&](int i, int j) {
    const world::CellState s = g.at(i, j);
    return s == world::CellState::Occupied || (s == world::CellState::Unknown && !unknown_is_free);
  };
  OccupancyGrid out(w, h, g.resolution(), g.origin(), world::CellState::Free);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (!blocking(i, j)) continue;
      out.set(i, j, world::CellState::Occupied);
      for (int dj = -reach; dj <= reach; ++dj)
        for (int di = -reach; di <= reach; ++di) {
          const double d =
              std::hypot(std::max(0.0, std::abs(di) - 0.5), std::max(0.0, std::abs(dj) - 0.5));
          if (d < rc && g.inBounds(i + di, j + dj))
            out.set(i + di, j + dj, world::CellState::Occupied);
        }
    }
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (j + 0.5 < rc || h - j - 0.5 < rc || i + 0.5 < rc || w - i - 0.5 < rc)
        out.set(i, j, world::CellState::Occupied);
  return out;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(int a, int b) { parent[find(a)] = find(b); }
};

// Union-find over the 4-neighbourhood of the brute-force traversable cells.
struct Components {
  const OccupancyGrid& grid;
  std::vector<char> ok;
  UnionFind uf;
  Components(const OccupancyGrid& g, double r)
      : grid(g), ok(bruteTraversable(g, r)), uf(ok.size()) {
    const int w = g.width();
    for (int j = 0; j < g.height(); ++j) {
      for (int i = 0; i < w; ++i) {
        const int k = j * w + i;
        if (!ok[k]) continue;
        if (i + 1 < w && ok[k + 1]) uf.join(k, k + 1);
        if (j + 1 < g.height() && ok[k + w]) uf.join(k, k + w);
      }
    }
  }
  int label(Vec2 p) {
    const auto c = grid.cellAt(p);
    if (!c) return -1;
    const int k = static_cast<int>(grid.index(c->i, c->j));
    return ok[k] ? uf.find(k) : -1;
  }
};

}  // namespace hybridnav::test
