#include "hybridnav/world/agent_system.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <tuple>
#include <utility>
#include <variant>

#include "hybridnav/world/distance_transform.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kContactSlack = 1e-9;  // overlap tolerated as touching (m)
constexpr int kBisections = 40;
constexpr int kMaxContactsPerStep = 4;
constexpr double kRelocationRadius = 3.0;  // m
constexpr double kReplanInterval = 1.0;    // s

Vec2 unit(Vec2 v) {
  const double n = v.norm();
  return n > 0.0 ? (1.0 / n) * v : Vec2{};
}

/// Right-hand perpendicular of a direction.
Vec2 rightOf(Vec2 e) {
  return {e.y, -e.x};
}

struct Feature {
  double signed_distance = kInf;  ///< negative inside (m)
  Vec2 normal{};                  ///< outward unit normal at the nearest boundary point
};

Feature boxFeature(Vec2 p, Vec2 lo, Vec2 hi) {
  const Vec2 d{p.x - std::clamp(p.x, lo.x, hi.x), p.y - std::clamp(p.y, lo.y, hi.y)};
  const double n = d.norm();
  if (n > 0.0) return {n, (1.0 / n) * d};
  Feature f{p.x - lo.x, {-1.0, 0.0}};
  if (hi.x - p.x < f.signed_distance) f = {hi.x - p.x, {1.0, 0.0}};
  if (p.y - lo.y < f.signed_distance) f = {p.y - lo.y, {0.0, -1.0}};
  if (hi.y - p.y < f.signed_distance) f = {hi.y - p.y, {0.0, 1.0}};
  f.signed_distance = -f.signed_distance;
  return f;
}

Feature shapeFeature(Vec2 p, const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    const Vec2 d = p - c->center;
    const double n = d.norm();
    return {n - c->radius, n > 0.0 ? (1.0 / n) * d : Vec2{1.0, 0.0}};
  }
  const Box& b = std::get<Box>(shape);
  const double co = std::cos(b.yaw), si = std::sin(b.yaw);
  const Vec2 d = p - b.center;
  Feature f = boxFeature({co * d.x + si * d.y, -si * d.x + co * d.y},
                         {-b.half_extents.x, -b.half_extents.y}, b.half_extents);
  f.normal = {co * f.normal.x - si * f.normal.y, si * f.normal.x + co * f.normal.y};
  return f;
}

/// Another agent's disc as a moving obstacle; `allowed` is the overlap it already had when the
/// move began (m), which the move may reduce but not deepen.
struct Disc {
  Vec2 centre{};
  double radius = 0.0;
  double allowed = 0.0;
};

/// Overlap of a disc with the static world (and discs): the deepest penetration (m, negative
/// when clear) and the penetration-weighted mean normal of everything it overlaps.
struct Contact {
  double penetration = -kInf;
  Vec2 normal{};
};

class Obstacles {
 public:
  Obstacles(const OccupancyGrid& grid, const std::vector<Shape>& shapes)
      : grid_(grid), shapes_(shapes) {}

  Contact contact(Vec2 p, double r, std::span<const Disc> discs = {}) const {
    Contact c;
    Vec2 sum{};
    auto consider = [&](const Feature& f) {
      const double pen = r - f.signed_distance;
      if (pen > c.penetration) c = {pen, f.normal};
      if (pen > 0.0) sum = sum + pen * f.normal;
    };
    const double res = grid_.resolution();
    const Vec2 o = grid_.origin();
    const CellIndex lo = grid_.cellAtUnchecked({p.x - r, p.y - r});
    const CellIndex hi = grid_.cellAtUnchecked({p.x + r, p.y + r});
    for (int j = lo.j; j <= hi.j; ++j)
      for (int i = lo.i; i <= hi.i; ++i)
        if (!grid_.isFree(i, j))
          consider(boxFeature(p, {o.x + i * res, o.y + j * res},
                              {o.x + (i + 1) * res, o.y + (j + 1) * res}));
    for (const Shape& s : shapes_) consider(shapeFeature(p, s));
    for (const Disc& d : discs) {
      const Vec2 away = p - d.centre;
      const double dist = away.norm();
      consider({dist - d.radius + d.allowed, dist > 0.0 ? (1.0 / dist) * away : Vec2{1.0, 0.0}});
    }
    if (sum.norm() > 0.0) c.normal = unit(sum);
    return c;
  }

  bool blocked(Vec2 p, double r, std::span<const Disc> discs = {}) const {
    return contact(p, r, discs).penetration > kContactSlack;
  }

  enum class OnContact { Reflect, Slide };

  /// Moves a disc by v over h seconds, never into an obstacle: at a contact (found by
  /// bisection) the velocity is reflected about the contact normal or loses its component into
  /// the obstacle, and the rest of the step goes on with the new velocity.
  void move(Vec2& p, Vec2& v, double h, double r, OnContact rule,
            std::span<const Disc> discs = {}) const {
    double remaining = h;
    for (int contacts = 0; contacts < kMaxContactsPerStep && remaining > 0.0; ++contacts) {
      const double length = v.norm() * remaining;
      if (length <= 0.0) return;
      const int chunks = std::max(1, static_cast<int>(std::ceil(length / (0.5 * r))));
      const double dt = remaining / chunks;
      bool hit = false;
      for (int c = 0; c < chunks && !hit; ++c) {
        const Vec2 step = dt * v;
        if (!blocked(p + step, r, discs)) {
          p = p + step;
          remaining -= dt;
          continue;
        }
        double lo = 0.0, hi = 1.0;
        for (int k = 0; k < kBisections; ++k) {
          const double mid = 0.5 * (lo + hi);
          (blocked(p + mid * step, r, discs) ? hi : lo) = mid;
        }
        const Vec2 n = contact(p + hi * step, r, discs).normal;
        p = p + lo * step;
        remaining -= lo * dt;
        const double vn = v.dot(n);
        if (rule == OnContact::Reflect) {
          v = vn < 0.0 ? v - (2.0 * vn) * n : -1.0 * v;
        } else {
          v = vn < 0.0 ? v - vn * n : Vec2{};
        }
        hit = true;
      }
      if (!hit) return;
    }
    if (rule == OnContact::Slide && remaining > 0.0) v = {};
  }

  /// The nearest spot within kRelocationRadius where the disc is clear, scanning rings.
  std::optional<Vec2> nearestClearSpot(Vec2 p, double r) const {
    if (!blocked(p, r)) return p;
    const double step = 0.5 * std::min(grid_.resolution(), r);
    for (double rho = step; rho <= kRelocationRadius; rho += step) {
      const int count = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * rho / step)));
      for (int a = 0; a < count; ++a) {
        const double phi = 2.0 * kPi * a / count;
        const Vec2 q{p.x + rho * std::cos(phi), p.y + rho * std::sin(phi)};
        if (!blocked(q, r)) return q;
      }
    }
    return std::nullopt;
  }

 private:
  const OccupancyGrid& grid_;
  const std::vector<Shape>& shapes_;
};

/// Closed-form patrol: lead-in from the start to waypoints[0], then the closed loop.
AgentState patrolState(const AgentSpec& s, double t) {
  AgentState st{s.position, {}, s.radius};
  if (s.waypoints.empty()) return st;
  double travelled = s.speed * t;
  auto along = [&](Vec2 a, Vec2 b) {
    const double len = distance(a, b);
    if (travelled <= len && len > 0.0) {
      st.position = a + (travelled / len) * (b - a);
      st.velocity = (s.speed / len) * (b - a);
      return true;
    }
    travelled -= len;
    return false;
  };
  if (along(s.position, s.waypoints[0])) return st;
  double cycle = 0.0;
  const std::size_t n = s.waypoints.size();
  for (std::size_t k = 0; k < n; ++k) cycle += distance(s.waypoints[k], s.waypoints[(k + 1) % n]);
  st.position = s.waypoints[0];
  if (cycle <= 0.0) return st;
  travelled = std::fmod(travelled, cycle);
  for (std::size_t k = 0; k < n; ++k)
    if (along(s.waypoints[k], s.waypoints[(k + 1) % n])) return st;
  return st;
}

std::string agentName(std::size_t i, AgentKind kind) {
  const char* k = kind == AgentKind::ConstantVelocity ? "constant velocity"
                  : kind == AgentKind::Patrol         ? "patrol"
                                                      : "pedestrian";
  return "agent " + std::to_string(i) + " (" + k + ")";
}

std::string point(Vec2 p) {
  return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
}

void requirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(std::string("agents.") + field + " must be positive and finite, got " +
                     std::to_string(value));
}

void requireNonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw InputError(std::string("agents.") + field + " must be >= 0 and finite, got " +
                     std::to_string(value));
}

bool isFinite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void AgentSystemConfig::validate() const {
  requirePositive(max_substep, "max_substep");
  requirePositive(relaxation_time, "relaxation_time");
  requireNonNegative(agent_strength, "agent_strength");
  requirePositive(agent_range, "agent_range");
  requireNonNegative(agent_cutoff, "agent_cutoff");
  requirePositive(field_of_view, "field_of_view");
  if (field_of_view > 2.0 * kPi)
    throw InputError("agents.field_of_view must be at most 2 pi rad, got " +
                     std::to_string(field_of_view));
  requireNonNegative(behind_weight, "behind_weight");
  if (behind_weight > 1.0)
    throw InputError("agents.behind_weight must be in [0, 1], got " +
                     std::to_string(behind_weight));
  requireNonNegative(passing_bias, "passing_bias");
  requireNonNegative(wall_strength, "wall_strength");
  requirePositive(wall_range, "wall_range");
  requireNonNegative(wall_cutoff, "wall_cutoff");
  requirePositive(max_speed_factor, "max_speed_factor");
  requirePositive(goal_tolerance, "goal_tolerance");
  requireNonNegative(route_clearance, "route_clearance");
  requireNonNegative(goal_clearance, "goal_clearance");
  requirePositive(lookahead, "lookahead");
  requirePositive(goal_timeout, "goal_timeout");
}

/// Clearance field and reachable regions of the static world, for pedestrian goals and routes.
struct AgentSystem::Terrain {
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

AgentSystem::Terrain::Terrain(const OccupancyGrid& grid, const std::vector<Shape>& shapes,
                              const std::vector<AgentSpec>& agents, const AgentSystemConfig& config)
    : width(grid.width()), height(grid.height()), res(grid.resolution()), origin(grid.origin()) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  blocked.assign(n, 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) blocked[index(i, j)] = !grid.isFree(i, j);
  const double half_diagonal = 0.5 * std::sqrt(2.0) * res;
  for (const Shape& s : shapes) {
    Vec2 centre_of_shape{}, reach{};
    if (const auto* c = std::get_if<Circle>(&s)) {
      centre_of_shape = c->center;
      reach = {c->radius, c->radius};
    } else {
      const Box& b = std::get<Box>(s);
      const double co = std::abs(std::cos(b.yaw)), si = std::abs(std::sin(b.yaw));
      centre_of_shape = b.center;
      reach = {co * b.half_extents.x + si * b.half_extents.y,
               si * b.half_extents.x + co * b.half_extents.y};
    }
    const int i0 = std::max(0, cellOf(centre_of_shape - reach) % width - 1);
    const int j0 = std::max(0, cellOf(centre_of_shape - reach) / width - 1);
    const int i1 = std::min(width - 1, cellOf(centre_of_shape + reach) % width + 1);
    const int j1 = std::min(height - 1, cellOf(centre_of_shape + reach) / width + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (shapeFeature(centre(index(i, j)), s).signed_distance < half_diagonal)
          blocked[index(i, j)] = 1;
  }

  // Nearest blocked cell of every cell: exact squared Euclidean transform, columns then rows.
  constexpr double kFar = 1e18;
  std::vector<double> d1(n), f, d;
  std::vector<int> arg_j(n), arg;
  LowerEnvelope envelope;
  auto resize = [&](int m) {
    f.resize(m);
    d.resize(m);
    arg.resize(m);
  };
  resize(height);
  for (int i = 0; i < width; ++i) {
    for (int j = 0; j < height; ++j) f[j] = blocked[index(i, j)] ? 0.0 : kFar;
    envelope.compute(f, d, arg);
    for (int j = 0; j < height; ++j) d1[index(i, j)] = d[j], arg_j[index(i, j)] = arg[j];
  }
  resize(width);
  site.assign(n, -1);
  clearance.assign(n, 0.0);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) f[i] = d1[index(i, j)];
    envelope.compute(f, d, arg);
    for (int i = 0; i < width; ++i) {
      const int c = index(i, j);
      if (d[i] < 0.5 * kFar) site[c] = index(arg[i], arg_j[index(arg[i], j)]);
      const double border = res * std::min({i + 0.5, width - i - 0.5, j + 0.5, height - j - 0.5});
      double obstacle = kInf;
      if (site[c] >= 0) {
        const double dx = std::max(0.0, std::abs(i - site[c] % width) - 0.5);
        const double dy = std::max(0.0, std::abs(j - site[c] / width) - 0.5);
        obstacle = res * std::hypot(dx, dy);
      }
      clearance[c] = std::min(border, obstacle);
    }
  }

  // Regions per route clearance, components of the starts, and goal candidates.
  region_of.assign(agents.size(), -1);
  label_of.assign(agents.size(), -1);
  goal_set_of.assign(agents.size(), -1);
  std::map<std::tuple<int, int, double>, int> goal_set_index;
  for (std::size_t a = 0; a < agents.size(); ++a) {
    const AgentSpec& spec = agents[a];
    if (spec.kind != AgentKind::Pedestrian) continue;
    const double threshold = spec.radius + config.route_clearance;
    auto it = std::find_if(regions.begin(), regions.end(),
                           [&](const Region& r) { return r.threshold == threshold; });
    if (it == regions.end()) {
      Region r{threshold, std::vector<int>(n, -1)};
      int next_label = 0;
      for (int c = 0; c < static_cast<int>(n); ++c) {
        if (r.label[c] >= 0 || clearance[c] < threshold) continue;
        std::queue<int> open;
        open.push(c);
        r.label[c] = next_label;
        while (!open.empty()) {
          const int u = open.front();
          open.pop();
          forNeighbours(
              u, [&](int m) { return clearance[m] >= threshold; },
              [&](int m, bool) {
                if (r.label[m] < 0) {
                  r.label[m] = next_label;
                  open.push(m);
                }
              });
        }
        ++next_label;
      }
      regions.push_back(std::move(r));
      it = regions.end() - 1;
    }
    const int region = static_cast<int>(it - regions.begin());
    region_of[a] = region;
    // The component of the start: the nearest region cell reachable through unblocked cells.
    const int start = cellOf(spec.position);
    int label = -1;
    {
      std::vector<std::uint8_t> seen(n, 0);
      std::queue<int> open;
      open.push(start);
      seen[start] = 1;
      while (!open.empty() && label < 0) {
        const int u = open.front();
        open.pop();
        if (it->label[u] >= 0) {
          label = it->label[u];
          break;
        }
        forNeighbours(
            u, [&](int m) { return !blocked[m]; },
            [&](int m, bool) {
              if (!seen[m]) {
                seen[m] = 1;
                open.push(m);
              }
            });
      }
    }
    label_of[a] = label;
    if (label < 0 || !spec.waypoints.empty()) continue;
    const double goal_threshold = spec.radius + config.goal_clearance;
    const auto key = std::make_tuple(region, label, goal_threshold);
    if (const auto found = goal_set_index.find(key); found != goal_set_index.end()) {
      goal_set_of[a] = found->second;
      continue;
    }
    std::vector<int> cells, fallback;
    for (int c = 0; c < static_cast<int>(n); ++c) {
      if (it->label[c] != label) continue;
      fallback.push_back(c);
      if (clearance[c] >= goal_threshold) cells.push_back(c);
    }
    goal_sets.push_back(cells.empty() ? std::move(fallback) : std::move(cells));
    goal_set_of[a] = static_cast<int>(goal_sets.size()) - 1;
    goal_set_index[key] = goal_set_of[a];
  }
}

// ---------------------------------------------------------------------------------------------

AgentSystem::AgentSystem(std::vector<AgentSpec> agents, std::shared_ptr<const OccupancyGrid> grid,
                         std::vector<Shape> static_shapes, AgentSystemConfig config)
    : specs_(std::move(agents)),
      grid_(std::move(grid)),
      shapes_(std::move(static_shapes)),
      config_(config) {
  if (!grid_) throw InputError("agents: no occupancy grid given");
  config_.validate();
  const Obstacles world(*grid_, shapes_);
  bool any_pedestrian = false;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const AgentSpec& s = specs_[i];
    const std::string name = agentName(i, s.kind);
    if (!(s.radius > 0.0) || !std::isfinite(s.radius))
      throw InputError(name + ": radius must be positive and finite, got " +
                       std::to_string(s.radius));
    if (!isFinite(s.position) || !isFinite(s.velocity))
      throw InputError(name + ": position and velocity must be finite");
    if (!grid_->cellAt(s.position))
      throw InputError(name + ": position " + point(s.position) + " is outside the map");
    for (Vec2 w : s.waypoints)
      if (!isFinite(w)) throw InputError(name + ": waypoints must be finite");
    if (s.kind != AgentKind::ConstantVelocity && (!(s.speed > 0.0) || !std::isfinite(s.speed)))
      throw InputError(name + ": speed must be positive and finite, got " +
                       std::to_string(s.speed));
    AgentState start{s.position, s.velocity, s.radius};
    if (s.kind == AgentKind::Patrol) {
      // The disc must stay clear along the lead-in and the loop.
      std::vector<Vec2> route{s.position};
      route.insert(route.end(), s.waypoints.begin(), s.waypoints.end());
      if (!s.waypoints.empty()) route.push_back(s.waypoints.front());
      const double spacing = 0.5 * std::min(grid_->resolution(), s.radius);
      for (std::size_t k = 0; k + 1 < route.size() || k == 0; ++k) {
        const Vec2 a = route[k], b = k + 1 < route.size() ? route[k + 1] : route[k];
        const int samples = std::max(1, static_cast<int>(std::ceil(distance(a, b) / spacing)));
        for (int m = 0; m <= samples; ++m) {
          const Vec2 q = a + (static_cast<double>(m) / samples) * (b - a);
          if (world.blocked(q, s.radius))
            throw InputError(name + ": route from " + point(a) + " to " + point(b) +
                             " is blocked at " + point(q));
        }
      }
      start = patrolState(s, 0.0);
    } else {
      const auto clear = world.nearestClearSpot(s.position, s.radius);
      if (!clear)
        throw InputError(name + ": starts inside an obstacle at " + point(s.position) +
                         " with no clear spot within " + std::to_string(kRelocationRadius) + " m");
      start.position = *clear;
    }
    any_pedestrian |= s.kind == AgentKind::Pedestrian;
    initial_.push_back(start);
  }
  if (any_pedestrian) terrain_ = std::make_shared<const Terrain>(*grid_, shapes_, specs_, config_);
  reset(0);
}

void AgentSystem::reset(std::uint64_t seed) {
  time_ = 0.0;
  states_ = initial_;
  Rng master(seed);
  walkers_.assign(specs_.size(), Walker());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    walkers_[i].rng = Rng(master.fork());
    if (specs_[i].kind == AgentKind::Pedestrian) chooseGoal(i, false);
  }
}

std::optional<Vec2> AgentSystem::goal(std::size_t i) const {
  return walkers_.at(i).goal;
}

int AgentSystem::arrivals(std::size_t i) const {
  return walkers_.at(i).arrivals;
}

void AgentSystem::chooseGoal(std::size_t i, bool advance_waypoint) {
  Walker& w = walkers_[i];
  const AgentSpec& s = specs_[i];
  w.goal_since = time_;
  if (!s.waypoints.empty()) {
    if (advance_waypoint) w.waypoint = (w.waypoint + 1) % s.waypoints.size();
    w.goal = s.waypoints[w.waypoint];
  } else {
    const int set = terrain_->goal_set_of[i];
    if (set < 0) {
      w.goal.reset();
      w.route.clear();
      return;
    }
    const std::vector<int>& cells = terrain_->goal_sets[static_cast<std::size_t>(set)];
    Vec2 g{};
    for (int attempt = 0; attempt < 8; ++attempt) {
      g = terrain_->centre(cells[w.rng.uniformIndex(cells.size())]);
      if (distance(g, states_[i].position) > 2.0 * config_.goal_tolerance) break;
    }
    w.goal = g;
  }
  planRoute(i);
}

void AgentSystem::planRoute(std::size_t i) {
  Walker& w = walkers_[i];
  w.planned_at = time_;
  w.next = 0;
  const int label = terrain_->label_of[i];
  w.route = label < 0
                ? std::vector<Vec2>{*w.goal}
                : terrain_->route(terrain_->region_of[i], label, states_[i].position, *w.goal);
}

Vec2 AgentSystem::desiredDirection(std::size_t i) {
  Walker& w = walkers_[i];
  if (!w.goal) return {};
  const Vec2 p = states_[i].position;
  if (distance(p, *w.goal) < config_.goal_tolerance) {
    ++w.arrivals;
    chooseGoal(i, true);
    if (!w.goal) return {};
  } else if (time_ - w.goal_since > config_.goal_timeout) {
    chooseGoal(i, true);
    if (!w.goal) return {};
  }
  auto advance = [&] {
    while (w.next + 1 < w.route.size() && distance(p, w.route[w.next]) < config_.lookahead)
      ++w.next;
  };
  advance();
  if (time_ - w.planned_at > kReplanInterval && !terrain_->lineOfSight(p, w.route[w.next])) {
    planRoute(i);
    advance();
  }
  return unit(w.route[w.next] - p);
}

Vec2 AgentSystem::socialForce(std::size_t i, const std::vector<AgentState>& before,
                              std::span<const AgentState> obstacles, Vec2 e) const {
  const AgentState& me = before[i];
  const AgentSystemConfig& c = config_;
  Vec2 force = (1.0 / c.relaxation_time) * (specs_[i].speed * e - me.velocity);
  const double cos_half_view = std::cos(0.5 * c.field_of_view);
  const bool walking = e.squaredNorm() > 0.0;
  auto repel = [&](const AgentState& other) {
    const Vec2 d = me.position - other.position;
    const double dist = d.norm();
    const double contact = me.radius + other.radius;
    if (dist - contact > c.agent_cutoff) return;
    const Vec2 n = dist > 0.0 ? (1.0 / dist) * d : (walking ? rightOf(e) : Vec2{1.0, 0.0});
    const double magnitude = c.agent_strength * std::exp((contact - dist) / c.agent_range);
    const double ahead = walking ? -n.dot(e) : 1.0;  // cosine of the angle to the other
    const double weight = ahead >= cos_half_view ? 1.0 : c.behind_weight;
    force = force + (weight * magnitude) * n;
    if (walking && ahead > 0.0) force = force + (c.passing_bias * weight * magnitude) * rightOf(e);
  };
  for (std::size_t j = 0; j < before.size(); ++j)
    if (j != i) repel(before[j]);
  for (const AgentState& o : obstacles) repel(o);
  const Vec2 q = terrain_->nearestObstacle(me.position);
  const Vec2 away = me.position - q;
  const double dist = away.norm();
  if (dist > 0.0 && dist - me.radius <= c.wall_cutoff)
    force = force + (c.wall_strength * std::exp((me.radius - dist) / c.wall_range) / dist) * away;
  return force;
}

void AgentSystem::step(double dt, std::span<const AgentState> obstacles) {
  if (!(dt >= 0.0) || !std::isfinite(dt))
    throw InputError("agents: time step must be >= 0 and finite, got " + std::to_string(dt));
  if (dt == 0.0) return;
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / config_.max_substep - 1e-9)));
  const double h = dt / substeps;
  const double t0 = time_;
  const Obstacles world(*grid_, shapes_);
  std::vector<Disc> discs;
  for (int sub = 1; sub <= substeps; ++sub) {
    const std::vector<AgentState> before = states_;
    time_ = t0 + h * sub;
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      const AgentSpec& s = specs_[i];
      AgentState& st = states_[i];
      switch (s.kind) {
        case AgentKind::ConstantVelocity:
          world.move(st.position, st.velocity, h, st.radius, Obstacles::OnContact::Reflect);
          break;
        case AgentKind::Patrol:
          st = patrolState(s, time_);
          break;
        case AgentKind::Pedestrian: {
          const Vec2 e = desiredDirection(i);
          Vec2 v = before[i].velocity + h * socialForce(i, before, obstacles, e);
          const double cap = config_.max_speed_factor * s.speed;
          if (v.norm() > cap) v = cap * unit(v);
          // Other bodies are hard: those already moved this substep at their new positions.
          discs.clear();
          const double reach = st.radius + v.norm() * h + kContactSlack;
          auto addDisc = [&](const AgentState& o) {
            const double gap = distance(st.position, o.position) - o.radius;
            if (gap < reach)
              discs.push_back({o.position, o.radius, std::max(0.0, st.radius - gap)});
          };
          for (std::size_t j = 0; j < states_.size(); ++j)
            if (j != i) addDisc(states_[j]);
          for (const AgentState& o : obstacles) addDisc(o);
          world.move(st.position, v, h, st.radius, Obstacles::OnContact::Slide, discs);
          st.velocity = v;
          break;
        }
      }
    }
  }
}

}  // namespace hybridnav::world
