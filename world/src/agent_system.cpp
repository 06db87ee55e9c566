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

#include "agent_geometry.hpp"
#include "agent_terrain.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::world {
namespace {

using agent_detail::boxFeature;
using agent_detail::Feature;
using agent_detail::shapeFeature;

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
    throw core::InputError(std::string("agents.") + field + " must be positive and finite, got " +
                           std::to_string(value));
}

void requireNonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw core::InputError(std::string("agents.") + field + " must be >= 0 and finite, got " +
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
    throw core::InputError("agents.field_of_view must be at most 2 pi rad, got " +
                           std::to_string(field_of_view));
  requireNonNegative(behind_weight, "behind_weight");
  if (behind_weight > 1.0)
    throw core::InputError("agents.behind_weight must be in [0, 1], got " +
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

// ---------------------------------------------------------------------------------------------

AgentSystem::AgentSystem(std::vector<AgentSpec> agents, std::shared_ptr<const OccupancyGrid> grid,
                         std::vector<Shape> static_shapes, AgentSystemConfig config)
    : specs_(std::move(agents)),
      grid_(std::move(grid)),
      shapes_(std::move(static_shapes)),
      config_(config) {
  if (!grid_) throw core::InputError("agents: no occupancy grid given");
  config_.validate();
  const Obstacles world(*grid_, shapes_);
  bool any_pedestrian = false;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const AgentSpec& s = specs_[i];
    const std::string name = agentName(i, s.kind);
    if (!(s.radius > 0.0) || !std::isfinite(s.radius))
      throw core::InputError(name + ": radius must be positive and finite, got " +
                             std::to_string(s.radius));
    if (!isFinite(s.position) || !isFinite(s.velocity))
      throw core::InputError(name + ": position and velocity must be finite");
    if (!grid_->cellAt(s.position))
      throw core::InputError(name + ": position " + point(s.position) + " is outside the map");
    for (Vec2 w : s.waypoints)
      if (!isFinite(w)) throw core::InputError(name + ": waypoints must be finite");
    if (s.kind != AgentKind::ConstantVelocity && (!(s.speed > 0.0) || !std::isfinite(s.speed)))
      throw core::InputError(name + ": speed must be positive and finite, got " +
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
            throw core::InputError(name + ": route from " + point(a) + " to " + point(b) +
                                   " is blocked at " + point(q));
        }
      }
      start = patrolState(s, 0.0);
    } else {
      const auto clear = world.nearestClearSpot(s.position, s.radius);
      if (!clear)
        throw core::InputError(name + ": starts inside an obstacle at " + point(s.position) +
                               " with no clear spot within " + std::to_string(kRelocationRadius) +
                               " m");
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
  core::Rng master(seed);
  walkers_.assign(specs_.size(), Walker());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    walkers_[i].rng = core::Rng(master.fork());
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
    throw core::InputError("agents: time step must be >= 0 and finite, got " + std::to_string(dt));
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
