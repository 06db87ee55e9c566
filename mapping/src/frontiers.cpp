#include "hybridnav/mapping/frontiers.hpp"

#include <algorithm>

namespace hybridnav::mapping {

std::vector<Frontier> findFrontiers(const world::OccupancyGrid& belief, std::size_t min_cells) {
  using world::CellState;
  const int w = belief.width(), h = belief.height();
  auto isFrontier = [&](int i, int j) {
    if (belief.at(i, j) != CellState::Free) return false;
    constexpr int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d)
      if (belief.inBounds(i + dx[d], j + dy[d]) &&
          belief.at(i + dx[d], j + dy[d]) == CellState::Unknown)
        return true;
    return false;
  };
  std::vector<std::uint8_t> mark(static_cast<std::size_t>(w) * h, 0);  // 1 frontier, 2 taken
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) mark[belief.index(i, j)] = isFrontier(i, j);
  std::vector<Frontier> out;
  std::vector<world::CellIndex> stack;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (mark[belief.index(i, j)] != 1) continue;
      Frontier f;
      stack.assign(1, {i, j});
      mark[belief.index(i, j)] = 2;
      while (!stack.empty()) {
        const world::CellIndex c = stack.back();
        stack.pop_back();
        f.cells.push_back(c);
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int ni = c.i + di, nj = c.j + dj;
            if (!belief.inBounds(ni, nj) || mark[belief.index(ni, nj)] != 1) continue;
            mark[belief.index(ni, nj)] = 2;
            stack.push_back({ni, nj});
          }
      }
      if (f.cells.size() < min_cells) continue;
      world::Vec2 sum{};
      for (const auto& c : f.cells) sum = sum + belief.cellCenter(c);
      f.centroid = (1.0 / static_cast<double>(f.cells.size())) * sum;
      out.push_back(std::move(f));
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const Frontier& a, const Frontier& b) { return a.size() > b.size(); });
  return out;
}

}  // namespace hybridnav::mapping
