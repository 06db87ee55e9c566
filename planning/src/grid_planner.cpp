#include "hybridnav/planning/grid_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/distance_transform.hpp"

namespace hybridnav::planning {
namespace {

using world::CellIndex;
using world::CellState;
using world::OccupancyGrid;
using Clock = std::chrono::steady_clock;

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

double octile(int dx, int dy) {
  dx = std::abs(dx);
  dy = std::abs(dy);
  return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
}

struct Node {
  double f;
  double g;
  std::uint32_t index;
  bool operator<(const Node& o) const {  // max-heap: invert; ties prefer larger g
    return f > o.f || (f == o.f && g < o.g);
  }
};

enum class Stop { None, Timeout, Cancelled };

}  // namespace

struct GridPlanner::Impl {
  std::shared_ptr<const OccupancyGrid> grid;
  GridPlannerConfig config;
  std::map<double, std::vector<std::uint8_t>> blocked_by_radius;  // key: radius in cells
  // Search scratch, reused across queries.
  std::vector<double> g;
  std::vector<std::uint32_t> parent;
  std::vector<std::uint32_t> stamp;
  std::vector<std::uint8_t> closed;
  std::uint32_t generation = 0;

  int w() const { return grid->width(); }
  int h() const { return grid->height(); }
  std::uint32_t idx(int i, int j) const { return static_cast<std::uint32_t>(j * w() + i); }

  const std::vector<std::uint8_t>& blocked(double inflation_m) {
    const double r_cells = inflation_m / grid->resolution();
    auto it = blocked_by_radius.find(r_cells);
    if (it != blocked_by_radius.end()) return it->second;
    std::vector<std::uint8_t> base(static_cast<std::size_t>(w()) * h());
    for (int j = 0; j < h(); ++j)
      for (int i = 0; i < w(); ++i) {
        const CellState s = grid->at(i, j);
        base[idx(i, j)] =
            s == CellState::Occupied || (s == CellState::Unknown && !config.unknown_is_free);
      }
    // A cell is blocked when its centre lies within the radius of a blocked cell's square.
    return blocked_by_radius.emplace(r_cells, world::cellsNearBlocked(base, w(), h(), r_cells))
        .first->second;
  }

  /// Line of sight between cell centres: every cell the segment passes through is free, and
  /// where it passes exactly through a cell corner both cells beside the corner are free.
  bool lineOfSight(const std::vector<std::uint8_t>& b, CellIndex a, CellIndex c) const {
    int i = a.i, j = a.j;
    const int di = c.i - a.i, dj = c.j - a.j;
    const int si = di > 0 ? 1 : -1, sj = dj > 0 ? 1 : -1;
    const long adi = std::abs(di), adj = std::abs(dj);
    // Integer walk: compare crossing times of vertical vs horizontal cell edges exactly.
    long ni = 0, nj = 0;
    while (ni < adi || nj < adj) {
      // Next crossing times: (2 ni + 1) / (2 adi) vs (2 nj + 1) / (2 adj).
      const long lhs = (2 * ni + 1) * adj, rhs = (2 * nj + 1) * adi;
      if (nj >= adj || (ni < adi && lhs < rhs)) {
        i += si;
        ++ni;
      } else if (ni >= adi || lhs > rhs) {
        j += sj;
        ++nj;
      } else {  // exactly through a corner: both side cells must be free
        if (b[idx(i + si, j)] || b[idx(i, j + sj)]) return false;
        i += si;
        j += sj;
        ++ni;
        ++nj;
      }
      if (b[idx(i, j)]) return false;
    }
    return true;
  }

  Stop search(CellIndex s, CellIndex t, const std::vector<std::uint8_t>& b, bool theta,
              Clock::time_point deadline, const std::function<bool()>& cancel, bool& found) {
    found = false;
    const std::size_t n = static_cast<std::size_t>(w()) * h();
    if (g.size() != n) {
      g.assign(n, 0.0);
      parent.assign(n, 0);
      stamp.assign(n, 0);
      closed.assign(n, 0);
      generation = 0;
    }
    if (++generation == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      generation = 1;
    }
    auto seen = [&](std::uint32_t k) { return stamp[k] == generation; };
    auto visit = [&](std::uint32_t k, double gk, std::uint32_t p) {
      if (!seen(k)) {
        stamp[k] = generation;
        closed[k] = 0;
      }
      g[k] = gk;
      parent[k] = p;
    };
    std::priority_queue<Node> open;
    const std::uint32_t start = idx(s.i, s.j), goal = idx(t.i, t.j);
    visit(start, 0.0, start);
    open.push({octile(t.i - s.i, t.j - s.j), 0.0, start});
    std::size_t expansions = 0;
    while (!open.empty()) {
      const Node top = open.top();
      open.pop();
      if (closed[top.index] || top.g > g[top.index]) continue;
      closed[top.index] = 1;
      if (top.index == goal) {
        found = true;
        return Stop::None;
      }
      if ((++expansions & 4095u) == 0) {
        if (Clock::now() > deadline) return Stop::Timeout;
        if (cancel && cancel()) return Stop::Cancelled;
      }
      const int ci = static_cast<int>(top.index % static_cast<std::uint32_t>(w()));
      const int cj = static_cast<int>(top.index / static_cast<std::uint32_t>(w()));
      for (int d = 0; d < 8; ++d) {
        const int ni = ci + kDx[d], nj = cj + kDy[d];
        if (ni < 0 || nj < 0 || ni >= w() || nj >= h()) continue;
        const std::uint32_t nk = idx(ni, nj);
        if (b[nk]) continue;
        if (d >= 4 && (b[idx(ni, cj)] || b[idx(ci, nj)])) continue;  // no corner cutting
        if (seen(nk) && closed[nk]) continue;
        double gn = top.g + (d >= 4 ? kSqrt2 : 1.0);
        std::uint32_t pn = top.index;
        if (theta) {
          const std::uint32_t pp = parent[top.index];
          const CellIndex pc{static_cast<int>(pp % static_cast<std::uint32_t>(w())),
                             static_cast<int>(pp / static_cast<std::uint32_t>(w()))};
          if (pp != top.index && lineOfSight(b, pc, {ni, nj})) {
            gn = g[pp] + std::hypot(ni - pc.i, nj - pc.j);
            pn = pp;
          }
        }
        if (seen(nk) && g[nk] <= gn) continue;
        visit(nk, gn, pn);
        const double hn = theta ? std::hypot(t.i - ni, t.j - nj) : octile(t.i - ni, t.j - nj);
        open.push({gn + hn, gn, nk});
      }
    }
    return Stop::None;
  }

  std::vector<CellIndex> trace(CellIndex s, CellIndex t) const {
    std::vector<CellIndex> cells;
    std::uint32_t k = idx(t.i, t.j);
    const std::uint32_t start = idx(s.i, s.j);
    const auto W = static_cast<std::uint32_t>(w());
    while (true) {
      cells.push_back({static_cast<int>(k % W), static_cast<int>(k / W)});
      if (k == start) break;
      k = parent[k];
    }
    std::reverse(cells.begin(), cells.end());
    return cells;
  }
};

GridPlanner::GridPlanner(std::shared_ptr<const OccupancyGrid> grid, GridPlannerConfig config)
    : impl_(std::make_unique<Impl>()) {
  if (!grid) throw core::InputError("GridPlanner: no grid given");
  config.validate();
  impl_->grid = std::move(grid);
  impl_->config = config;
}

GridPlanner::~GridPlanner() = default;

std::string GridPlanner::name() const {
  return impl_->config.algorithm == GridAlgorithm::AStar ? "astar" : "thetastar";
}

bool GridPlanner::updateMap(const OccupancyGrid& belief) {
  Impl& m = *impl_;
  if (belief.width() != m.grid->width() || belief.height() != m.grid->height() ||
      belief.resolution() != m.grid->resolution() || !(belief.origin() == m.grid->origin()))
    throw core::InputError(
        "GridPlanner::updateMap: the belief's size or origin differs from the map's");
  m.grid = std::make_shared<const OccupancyGrid>(belief);
  m.blocked_by_radius.clear();
  return true;
}

std::optional<CellPath> GridPlanner::searchCells(CellIndex start, CellIndex goal,
                                                 double inflation_m) {
  Impl& m = *impl_;
  if (!m.grid->inBounds(start) || !m.grid->inBounds(goal)) return std::nullopt;
  const auto& b = m.blocked(inflation_m);
  if (b[m.idx(start.i, start.j)] || b[m.idx(goal.i, goal.j)]) return std::nullopt;
  bool found = false;
  m.search(start, goal, b, m.config.algorithm == GridAlgorithm::ThetaStar, Clock::time_point::max(),
           {}, found);
  if (!found) return std::nullopt;
  CellPath out;
  out.cells = m.trace(start, goal);
  out.length_cells = m.g[m.idx(goal.i, goal.j)];
  return out;
}

PlanResult GridPlanner::plan(const world::Pose2D& start, const world::Pose2D& goal,
                             const PlanRequest& request) {
  request.validate();
  if (!world::isFinite(start) || !world::isFinite(goal))
    throw core::InputError("GridPlanner: start and goal must be finite");
  const auto t0 = Clock::now();
  Impl& m = *impl_;
  PlanResult result;
  auto finish = [&](PlanStatus status) {
    result.status = status;
    result.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  };
  const auto sc = m.grid->cellAt(start.position());
  const auto gc = m.grid->cellAt(goal.position());
  if (!sc || !gc) return finish(PlanStatus::OutOfBounds);
  const auto& b = m.blocked(request.robot_radius + request.clearance_margin);
  if (b[m.idx(sc->i, sc->j)]) return finish(PlanStatus::StartOccupied);
  if (b[m.idx(gc->i, gc->j)]) return finish(PlanStatus::GoalOccupied);
  bool found = false;
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(request.time_limit));
  const Stop stop = m.search(*sc, *gc, b, m.config.algorithm == GridAlgorithm::ThetaStar, deadline,
                             request.cancel, found);
  if (stop == Stop::Timeout) return finish(PlanStatus::TimeCap);
  if (stop == Stop::Cancelled) return finish(PlanStatus::Cancelled);
  if (!found) return finish(PlanStatus::NoPath);

  // Keep the turning points only; the exact start and goal replace their cells' centres.
  const std::vector<CellIndex> cells = m.trace(*sc, *gc);
  std::vector<world::Vec2> points{start.position()};
  for (std::size_t k = 1; k + 1 < cells.size(); ++k) {
    const int ax = cells[k].i - cells[k - 1].i, ay = cells[k].j - cells[k - 1].j;
    const int bx = cells[k + 1].i - cells[k].i, by = cells[k + 1].j - cells[k].j;
    if (ax * by - ay * bx != 0 || ax * bx + ay * by <= 0)
      points.push_back(m.grid->cellCenter(cells[k]));
  }
  points.push_back(goal.position());
  for (std::size_t k = 0; k < points.size(); ++k) {
    double heading = goal.theta;
    if (k == 0)
      heading = start.theta;
    else if (k + 1 < points.size()) {
      const world::Vec2 d = points[k + 1] - points[k];
      heading = std::atan2(d.y, d.x);
    }
    result.path.push_back({points[k].x, points[k].y, heading});
  }
  result.cost = pathLength(result.path);
  return finish(PlanStatus::Exact);
}

}  // namespace hybridnav::planning
