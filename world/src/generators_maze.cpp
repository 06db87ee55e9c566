// Maze generator: randomised depth-first search over a cell lattice, then optional braiding.
#include <array>
#include <vector>

#include "generators_internal.hpp"

namespace hybridnav::world::detail {
namespace {

// Passages of a cols x rows lattice: east[c + r cols] opens (c, r)-(c+1, r), north[...] opens
// (c, r)-(c, r+1).
struct Passages {
  int cols, rows;
  std::vector<char> east, north;
  Passages(int c, int r)
      : cols(c), rows(r), east(static_cast<std::size_t>(c * r), 0), north(east) {}
  int id(int c, int r) const { return c + r * cols; }
};

struct Step {
  int dc, dr;
};
constexpr std::array<Step, 4> kSteps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

bool inside(const Passages& p, int c, int r) {
  return c >= 0 && r >= 0 && c < p.cols && r < p.rows;
}

char& passage(Passages& p, int c, int r, Step s) {
  if (s.dc == 1) return p.east[p.id(c, r)];
  if (s.dc == -1) return p.east[p.id(c - 1, r)];
  if (s.dr == 1) return p.north[p.id(c, r)];
  return p.north[p.id(c, r - 1)];
}

int degree(Passages& p, int c, int r) {
  int n = 0;
  for (Step s : kSteps)
    if (inside(p, c + s.dc, r + s.dr) && passage(p, c, r, s)) ++n;
  return n;
}

// Recursive backtracker (iterative): a spanning tree of the lattice.
void carveSpanningTree(Passages& p, core::Rng& rng) {
  std::vector<char> visited(static_cast<std::size_t>(p.cols * p.rows), 0);
  const int c0 = rng.uniformInt(0, p.cols - 1), r0 = rng.uniformInt(0, p.rows - 1);
  std::vector<std::array<int, 2>> stack{{c0, r0}};
  visited[p.id(c0, r0)] = 1;
  std::vector<Step> options;
  while (!stack.empty()) {
    const auto [c, r] = stack.back();
    options.clear();
    for (Step s : kSteps)
      if (inside(p, c + s.dc, r + s.dr) && !visited[p.id(c + s.dc, r + s.dr)]) options.push_back(s);
    if (options.empty()) {
      stack.pop_back();
      continue;
    }
    const Step s = options[rng.uniformIndex(options.size())];
    passage(p, c, r, s) = 1;
    visited[p.id(c + s.dc, r + s.dr)] = 1;
    stack.push_back({c + s.dc, r + s.dr});
  }
}

void braid(Passages& p, double probability, core::Rng& rng) {
  std::vector<std::array<int, 2>> dead_ends;
  for (int r = 0; r < p.rows; ++r)
    for (int c = 0; c < p.cols; ++c)
      if (degree(p, c, r) == 1) dead_ends.push_back({c, r});
  for (std::size_t k = dead_ends.size(); k > 1; --k)  // Fisher-Yates
    std::swap(dead_ends[k - 1], dead_ends[rng.uniformIndex(k)]);
  std::vector<Step> closed;
  for (const auto& [c, r] : dead_ends) {
    const bool open_it = rng.bernoulli(probability);
    if (!open_it || degree(p, c, r) != 1) continue;
    closed.clear();
    for (Step s : kSteps)
      if (inside(p, c + s.dc, r + s.dr) && !passage(p, c, r, s)) closed.push_back(s);
    if (!closed.empty()) passage(p, c, r, closed[rng.uniformIndex(closed.size())]) = 1;
  }
}

}  // namespace

OccupancyGrid drawMaze(const MazeConfig& config, core::Rng& rng) {
  Passages p(config.cols, config.rows);
  carveSpanningTree(p, rng);
  if (config.braid > 0.0) braid(p, config.braid, rng);

  const double res = config.resolution;
  const int k = toCells(config.corridor_width, res), w = toCells(config.wall_thickness, res);
  const int pitch = k + w;
  OccupancyGrid grid(config.cols * pitch + w, config.rows * pitch + w, res, {},
                     CellState::Occupied);
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.cols; ++c) {
      const int i0 = w + c * pitch, j0 = w + r * pitch;
      fillCells(grid, i0, j0, i0 + k, j0 + k, CellState::Free);
      if (c + 1 < p.cols && p.east[p.id(c, r)])
        fillCells(grid, i0 + k, j0, i0 + pitch, j0 + k, CellState::Free);
      if (r + 1 < p.rows && p.north[p.id(c, r)])
        fillCells(grid, i0, j0 + k, i0 + k, j0 + pitch, CellState::Free);
    }
  }
  return grid;
}

}  // namespace hybridnav::world::detail
