#include "hybridnav/planning/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/distance_map.hpp"
#include "hybridnav/mapping/frontiers.hpp"
#include "hybridnav/planning/limits.hpp"

namespace hybridnav::planning {
namespace {

using world::CellState;
using world::OccupancyGrid;
using world::Vec2;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEscape = 0.3;        // (m)
constexpr double kTightMargin = 0.05;  // goal clearance beyond the radius in a tight room (m)

/// Route lengths (m) from `from` over known-free cells that leave the robot `radius` of
/// clearance (8-connected Dijkstra); infinity where no such route exists. Cells within
/// kEscape of `from` pass regardless of clearance, so a robot stopped against a wall can
/// still leave.
std::vector<double> wavefront(const OccupancyGrid& belief, const mapping::DistanceMap& distance,
                              Vec2 from, double radius) {
  std::vector<double> cost(belief.cells().size(), kInf);
  const auto start = belief.cellAt(from);
  if (!start) return cost;
  const double res = belief.resolution();
  auto passable = [&](int i, int j) {
    return belief.at(i, j) == CellState::Free &&
           (distance.cellDistance(i, j) - 0.5 * res >= radius ||
            world::distance(belief.cellCenter(i, j), from) <= radius + kEscape);
  };
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const std::size_t s = belief.index(start->i, start->j);
  cost[s] = 0.0;
  open.emplace(0.0, s);
  const int w = belief.width();
  while (!open.empty()) {
    const auto [c, k] = open.top();
    open.pop();
    if (c > cost[k]) continue;
    const int ci = static_cast<int>(k % w), cj = static_cast<int>(k / w);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int ni = ci + di, nj = cj + dj;
        if (!belief.inBounds(ni, nj) || !passable(ni, nj)) continue;
        const double nc = c + (di && dj ? std::sqrt(2.0) : 1.0) * res;
        const std::size_t nk = belief.index(ni, nj);
        if (nc < cost[nk]) {
          cost[nk] = nc;
          open.emplace(nc, nk);
        }
      }
  }
  return cost;
}

/// True when no unknown cell lies within `radius` of p.
bool surroundingsSeen(const OccupancyGrid& belief, Vec2 p, double radius) {
  const auto c = belief.cellAt(p);
  if (!c) return true;
  const int r = static_cast<int>(std::ceil(radius / belief.resolution()));
  for (int j = c->j - r; j <= c->j + r; ++j)
    for (int i = c->i - r; i <= c->i + r; ++i)
      if (belief.inBounds(i, j) && world::distance(belief.cellCenter(i, j), p) <= radius &&
          belief.at(i, j) == CellState::Unknown)
        return false;
  return true;
}

/// True when the segment a-b crosses no occupied cell of the belief (sampled at half a cell).
bool lineOfSight(const OccupancyGrid& belief, Vec2 a, Vec2 b) {
  const int n =
      std::max(1, static_cast<int>(std::ceil(world::distance(a, b) / (0.5 * belief.resolution()))));
  for (int k = 0; k <= n; ++k)
    if (belief.at(belief.cellAtUnchecked(a + (static_cast<double>(k) / n) * (b - a))) ==
        CellState::Occupied)
      return false;
  return true;
}

}  // namespace

void ExplorationConfig::validate() const {
  navigator.validate();
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw core::InputError(std::string("exploration.") + field + " must be positive, got " +
                             std::to_string(v));
  };
  positive(seen_radius, "seen_radius");
  positive(leg_time_limit, "leg_time_limit");
  positive(revisit_radius, "revisit_radius");
  positive(approach_radius, "approach_radius");
  if (!(goal_clearance_margin >= 0.0 && goal_clearance_margin <= kMaxClearanceMargin))
    throw core::InputError("exploration.goal_clearance_margin must be in [0, " +
                           std::to_string(kMaxClearanceMargin) + "] m, got " +
                           std::to_string(goal_clearance_margin));
  if (max_goals < 1)
    throw core::InputError("exploration.max_goals must be >= 1, got " + std::to_string(max_goals));
}

double exploredFraction(const OccupancyGrid& belief, const OccupancyGrid& truth, Vec2 start) {
  if (belief.width() != truth.width() || belief.height() != truth.height())
    throw core::InputError("explored fraction: the belief and the true grid differ in size");
  const auto s = truth.cellAt(start);
  if (!s || truth.at(s->i, s->j) != CellState::Free) return 0.0;
  std::vector<std::uint8_t> seen(truth.cells().size(), 0);
  std::vector<std::size_t> stack{truth.index(s->i, s->j)};
  seen[stack.back()] = 1;
  std::size_t total = 0, known = 0;
  const int w = truth.width();
  while (!stack.empty()) {
    const std::size_t k = stack.back();
    stack.pop_back();
    ++total;
    const int ci = static_cast<int>(k % w), cj = static_cast<int>(k / w);
    if (belief.at(ci, cj) == CellState::Free) ++known;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int ni = ci + di, nj = cj + dj;
        if (!truth.inBounds(ni, nj) || truth.at(ni, nj) != CellState::Free) continue;
        const std::size_t nk = truth.index(ni, nj);
        if (seen[nk]) continue;
        seen[nk] = 1;
        stack.push_back(nk);
      }
  }
  return static_cast<double>(known) / static_cast<double>(total);
}

namespace {

/// The next leg's goal on the current belief, or none (`skipped` tells whether frontiers were
/// left out because an earlier leg failed to see them).
struct GoalChoice {
  std::optional<ExplorationLeg> leg;
  bool skipped = false;
};

GoalChoice chooseGoal(const OccupancyGrid& belief, Vec2 robot, const std::vector<Vec2>& failed,
                      const ExplorationConfig& config, double radius) {
  const mapping::DistanceMap distance(belief);
  const std::vector<double> cost = wavefront(belief, distance, robot, radius);
  const double res = belief.resolution();
  const int reach = static_cast<int>(std::ceil(config.approach_radius / res));

  // The reachable cell with `clearance` of room nearest `target`, within approach_radius and
  // in line of sight of it (a frontier in a narrow door is looked through, not driven into).
  const auto approach = [&](const world::CellIndex& target,
                            double clearance) -> std::optional<std::pair<Vec2, double>> {
    const Vec2 t = belief.cellCenter(target);
    std::optional<std::pair<Vec2, double>> goal;
    double to_target = kInf;
    for (int j = target.j - reach; j <= target.j + reach; ++j)
      for (int i = target.i - reach; i <= target.i + reach; ++i) {
        if (!belief.inBounds(i, j)) continue;
        const double route = cost[belief.index(i, j)];
        const Vec2 p = belief.cellCenter(i, j);
        const double d = world::distance(p, t);
        if (!std::isfinite(route) || d > config.approach_radius || d >= to_target ||
            distance.cellDistance(i, j) - 0.5 * res < clearance || !lineOfSight(belief, p, t))
          continue;
        to_target = d;
        goal.emplace(p, route);
      }
    return goal;
  };

  // Per frontier, two targets: its most central cell and its cell nearest by route.
  struct Targets {
    std::size_t size;
    const world::CellIndex* central;
    const world::CellIndex* nearest;
  };
  const std::vector<mapping::Frontier> frontiers =
      mapping::findFrontiers(belief, config.min_frontier_cells);
  std::vector<Targets> targets;
  for (const mapping::Frontier& f : frontiers) {
    Targets t{f.size(), &f.cells.front(), nullptr};
    double to_centroid = kInf, nearest_cost = kInf;
    for (const world::CellIndex& c : f.cells) {
      if (const double d = world::distance(belief.cellCenter(c), f.centroid); d < to_centroid) {
        to_centroid = d;
        t.central = &c;
      }
      if (const double r = cost[belief.index(c.i, c.j)]; r < nearest_cost) {
        nearest_cost = r;
        t.nearest = &c;
      }
    }
    targets.push_back(t);
  }

  // Passes from the most to the least comfortable (central target with room, then with bare
  // room, then the nearest cell likewise); the first pass that finds any goal decides, by
  // the shortest route.
  GoalChoice out;
  const double roomy = radius + config.goal_clearance_margin, tight = radius + kTightMargin;
  for (int pass = 0; pass < 4 && !out.leg; ++pass) {
    const double clearance = pass % 2 == 0 ? roomy : tight;
    for (const Targets& f : targets) {
      const world::CellIndex* target = pass < 2 ? f.central : f.nearest;
      if (!target) continue;
      const Vec2 t = belief.cellCenter(*target);
      if (std::any_of(failed.begin(), failed.end(), [&](const Vec2& q) {
            return world::distance(t, q) < config.revisit_radius;
          })) {
        out.skipped = true;
        continue;
      }
      const auto goal = approach(*target, clearance);
      if (goal && (!out.leg || goal->second < out.leg->path_distance)) {
        out.leg.emplace();
        out.leg->goal = goal->first;
        out.leg->target = t;
        out.leg->frontier_cells = f.size;
        out.leg->path_distance = goal->second;
      }
    }
  }
  return out;
}

}  // namespace

ExplorationResult explore(GlobalPlanner& planner, LocalController& controller,
                          world::Simulator& sim, ExplorationConfig config, std::uint64_t seed) {
  config.navigator.map_mode = MapMode::Unknown;
  config.validate();
  const double radius = sim.scene().robot.footprint.boundingRadius();
  NavigationSession session(planner, controller, config.navigator, sim, seed);
  const Vec2 start = session.state().pose.position();

  ExplorationResult out;
  std::vector<Vec2> failed;  // targets whose leg ended without seeing them
  while (!session.episodeOver() && static_cast<int>(out.legs.size()) < config.max_goals) {
    GoalChoice choice = chooseGoal(session.belief()->grid(), session.state().pose.position(),
                                   failed, config, radius);
    if (!choice.leg) {
      out.complete = !choice.skipped;
      break;
    }
    ExplorationLeg& leg = *choice.leg;
    // The leg ends once the target's surroundings are seen (checked when the belief changed).
    std::uint64_t version = session.belief()->version();
    const auto seen = [&] {
      if (session.belief()->version() == version) return false;
      version = session.belief()->version();
      return surroundingsSeen(session.belief()->grid(), leg.target, config.seen_radius);
    };
    const double budget =
        config.leg_time_limit + 2.0 * leg.path_distance / sim.scene().robot.limits.v_max;
    leg.outcome = session.driveTo({leg.goal.x, leg.goal.y, 0.0}, budget, seen);
    leg.end_time = session.state().time;
    // A target still unseen after its leg is not tried again (the map grows on every leg
    // that saw its target, so exploration cannot cycle).
    if (leg.outcome != LegOutcome::Stopped) failed.push_back(leg.target);
    out.legs.push_back(leg);
  }
  out.map = *session.belief();
  out.navigation = session.finish();
  out.explored_fraction = exploredFraction(out.map->grid(), *sim.scene().grid, start);
  return out;
}

}  // namespace hybridnav::planning
