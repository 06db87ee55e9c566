#include "hybridnav/planning/navigator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/distance_map.hpp"
#include "hybridnav/mapping/map_files.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/mapping/scan_repair.hpp"
#include "hybridnav/mapping/tracking.hpp"
#include "hybridnav/planning/limits.hpp"

namespace hybridnav::planning {
namespace {

using world::Pose2D;
using world::Twist;

constexpr double kEscapeSearch = 0.6;  // how far to look for room after a contact (m)
constexpr double kEscapeRoom = 0.02;   // clearance beyond the radius that counts as room (m)

void requirePositive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw core::InputError(std::string("navigator.") + field + " must be positive, got " +
                           std::to_string(v));
}

/// True when every point along the path (sampled at a quarter of a cell) keeps `keep` metres
/// from the belief's obstacles.
bool pathClear(const std::vector<Pose2D>& path, const mapping::DistanceMap& distance, double keep,
               double step) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    const world::Vec2 a = path[k - 1].position(), b = path[k].position();
    const int n = std::max(1, static_cast<int>(std::ceil(world::distance(a, b) / step)));
    for (int s = (k == 1 ? 1 : 0); s <= n; ++s)
      if (distance.clearance(a + (static_cast<double>(s) / n) * (b - a)) < keep) return false;
  }
  return true;
}

}  // namespace

void NavigatorConfig::validate() const {
  waypoints.validate();
  requirePositive(plan_time_limit, "plan_time_limit");
  if (plan_time_limit > kMaxPlanTimeLimit)
    throw core::InputError("navigator.plan_time_limit must be at most " +
                           std::to_string(kMaxPlanTimeLimit) + " s (the limit), got " +
                           std::to_string(plan_time_limit));
  requirePositive(replan_deviation, "replan_deviation");
  requirePositive(stuck_distance, "stuck_distance");
  requirePositive(stuck_time, "stuck_time");
  requirePositive(replan_interval, "replan_interval");
  if (!(clearance_margin >= 0.0 && clearance_margin <= kMaxClearanceMargin))
    throw core::InputError("navigator.clearance_margin must be in [0, " +
                           std::to_string(kMaxClearanceMargin) + "] m, got " +
                           std::to_string(clearance_margin));
  if (mapping_interval < 1)
    throw core::InputError("navigator.mapping_interval must be >= 1, got " +
                           std::to_string(mapping_interval));
  if (recovery_backup_time < 0.0 || recovery_rotate_time < 0.0)
    throw core::InputError("navigator: recovery times must be >= 0");
  perception.validate();
}

const char* legOutcomeName(LegOutcome outcome) {
  switch (outcome) {
    case LegOutcome::Reached:
      return "reached";
    case LegOutcome::Stopped:
      return "stopped";
    case LegOutcome::LegTimedOut:
      return "leg timeout";
    case LegOutcome::EpisodeOver:
      return "episode over";
  }
  return "?";
}

struct NavigationSession::Impl {
  GlobalPlanner* planner;
  LocalController* controller;
  NavigatorConfig config;
  world::Simulator* sim;
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double radius = 0.0, keep = 0.0;
  bool online = false;
  NavigationResult out;
  const world::StepResult* state = nullptr;
  std::optional<mapping::OccupancyMap> belief;
  std::optional<mapping::DistanceMap> distance;  // the belief's clearance (path validity)
  bool map_dirty = false, planned = false;
  int step = 0, snapshot_every = 0;
  std::vector<float> repaired;                    // the scan with dead beams filled from the map
  std::optional<mapping::Perception> perception;  // tracks of what the map lacks
  std::vector<float> map_scan;                    // the scan without moving returns

  // The current leg.
  Pose2D goal{};
  WaypointHandoff handoff;
  bool have_plan = false, path_blocked = false;
  double last_plan_time = -1e9;

  void plan(const Pose2D& from) {
    PlanRequest request;
    request.time_limit = config.plan_time_limit;
    request.robot_radius = radius;
    auto attempt = [&](double margin) {
      request.clearance_margin = margin;
      PlanResult r = planner->plan(from, goal, request);
      if (r.status != PlanStatus::StartOccupied) return r;
      // Pressed against an obstacle (after a contact): plan from the nearest pose with the
      // margin's room and drive there first.
      if (const auto escape =
              nearestRoom(from.position(), radius + std::max(margin, kEscapeRoom))) {
        PlanResult e = planner->plan({escape->x, escape->y, from.theta}, goal, request);
        if (e.solved()) {
          e.path.insert(e.path.begin(), from);
          e.cost = pathLength(e.path);
          return e;
        }
      }
      return r;
    };
    PlanResult r = attempt(config.clearance_margin);
    // A tight passage may admit the robot without the comfort margin.
    if (!r.solved() && config.clearance_margin > 0.0) r = attempt(0.0);
    if (!planned) out.first_plan_status = r.status;
    planned = true;
    last_plan_time = state->time;
    if (!r.solved()) {
      // Keep tracking the old path if there is one; otherwise head straight for the goal.
      if (!have_plan) handoff = WaypointHandoff({from, goal}, config.waypoints);
      return;
    }
    if (out.first_path.empty()) out.first_path = r.path;
    out.path = r.path;
    handoff = WaypointHandoff(r.path, config.waypoints);
    out.waypoints = handoff.waypoints();
    have_plan = true;
  }

  // The closest point within kEscapeSearch of p with at least `room` of clearance.
  std::optional<world::Vec2> nearestRoom(world::Vec2 p, double room) const {
    const world::OccupancyGrid& grid = online ? belief->grid() : *sim->scene().grid;
    const double res = grid.resolution();
    const auto c = grid.cellAt(p);
    if (!c) return std::nullopt;
    const int reach = static_cast<int>(std::ceil(kEscapeSearch / res));
    std::optional<world::Vec2> best;
    double best_d = kEscapeSearch;
    for (int j = c->j - reach; j <= c->j + reach; ++j)
      for (int i = c->i - reach; i <= c->i + reach; ++i) {
        if (grid.at(i, j) == world::CellState::Occupied) continue;
        const world::Vec2 q = grid.cellCenter(i, j);
        const double d = world::distance(p, q);
        if (d < best_d && distance->clearance(q) >= room) {
          best_d = d;
          best = q;
        }
      }
    return best;
  }

  void record() {
    out.trajectory.push_back({state->time, state->pose});
    out.twists.push_back(state->twist);
    out.agent_tracks.push_back(sim->agents());
    if (snapshot_every && step % snapshot_every == 0 &&
        static_cast<int>(out.scans.size()) < config.scan_snapshots)
      out.scans.push_back({state->pose, state->scan});
  }

  // The perception step on the current scan (before the belief integrates it).
  void perceive() {
    if (perception) perception->update(state->time, state->pose, sim->scene().lidar, state->scan);
  }

  // The scan as the controller gets it: dead beams filled from the map (and the tracks).
  std::span<const float> controllerScan() {
    if (!config.fill_dead_beams ||
        std::find(state->scan.begin(), state->scan.end(), 0.0f) == state->scan.end())
      return state->scan;
    const world::Scene& scene = sim->scene();
    const world::OccupancyGrid& map = online ? belief->grid() : *scene.grid;
    repaired.assign(state->scan.begin(), state->scan.end());
    if (perception)
      mapping::fillDeadBeams(map, perception->tracks(), state->time, state->pose, scene.lidar,
                             repaired);
    else
      mapping::fillDeadBeams(map, state->pose, scene.lidar, repaired);
    return repaired;
  }

  bool episodeOver() const {
    return state->timed_out ||
           (state->collided && sim->config().collision_mode == world::CollisionMode::EndEpisode);
  }

  // Inserts the current scan into the belief, without the returns of tracks that move or are
  // not known to stand still yet: people do not belong in the map. The changed cells, if any.
  std::optional<mapping::CellBox> integrateScan() {
    std::span<const float> scan = state->scan;
    if (perception) {
      map_scan.assign(state->scan.begin(), state->scan.end());
      if (perception->maskMovingReturns(map_scan) > 0) scan = map_scan;
    }
    belief->insertScan(state->pose, sim->scene().lidar, scan);
    const std::optional<mapping::CellBox> box = belief->takeChanges();
    if (box && perception) perception->updateMap(belief->grid(), *box);
    return box;
  }

  // Online mapping after a step: integrates the scan, flags the path when newly seen
  // obstacles block it, and returns whether to replan now.
  bool updateBelief() {
    if (!online || step % config.mapping_interval != 0) return false;
    if (const auto box = integrateScan()) {
      const world::OccupancyGrid& grid = belief->grid();
      distance->update(grid, box->i0, box->j0, box->i1, box->j1);
      map_dirty = true;
      if (have_plan && !pathClear(out.path, *distance, keep, 0.25 * grid.resolution()))
        path_blocked = true;
    }
    // Newly seen obstacles on the path: replan, at most once per replan interval.
    if ((path_blocked || !have_plan) && map_dirty &&
        state->time - last_plan_time >= std::min(0.5, config.replan_interval)) {
      planner->updateMap(belief->grid());
      map_dirty = false;
      path_blocked = false;
      return true;
    }
    return false;
  }

  LegOutcome driveTo(const Pose2D& leg_goal, double leg_time_limit,
                     const std::function<bool()>& stop) {
    const world::Scene& scene = sim->scene();
    goal = leg_goal;
    sim->setGoal(goal);
    if (episodeOver()) return LegOutcome::EpisodeOver;
    if (world::distance(state->pose.position(), goal.position()) <= scene.goal_tolerance)
      return LegOutcome::Reached;
    const double leg_start = state->time;
    have_plan = false;
    path_blocked = false;
    if (config.use_global_plan) {
      plan(state->pose);
    } else {
      handoff = WaypointHandoff({state->pose, goal}, config.waypoints);
      if (!planned) out.first_plan_status = PlanStatus::Exact;
      planned = true;
    }

    std::deque<std::pair<double, world::Vec2>> history;  // (time, position): stuck detection
    double recovery_until = -1.0, backup_until = -1.0;
    for (;;) {
      handoff.update(state->pose);
      Twist cmd;
      if (state->time < recovery_until) {
        const bool backing = state->time < backup_until;
        const double v_back = scene.robot.limits.v_min < 0.0 ? 0.5 * scene.robot.limits.v_min : 0.0;
        cmd = backing ? Twist{v_back, 0.0} : Twist{0.0, scene.robot.limits.w_max};
      } else {
        Observation obs;
        obs.pose = state->pose;
        obs.twist = state->twist;
        obs.scan = controllerScan();
        if (perception) obs.tracks = perception->tracks();
        obs.lidar = scene.lidar;
        obs.waypoint = handoff.current();
        obs.next_waypoint = handoff.next();
        obs.goal = goal;
        obs.final_waypoint = handoff.atLast();
        obs.dt = sim->config().dt;
        cmd = controller->command(obs);
      }
      state = &sim->step(cmd);
      ++step;
      record();
      perceive();
      if (state->reached_goal) return LegOutcome::Reached;
      if (episodeOver()) return LegOutcome::EpisodeOver;

      bool replan = updateBelief();
      if (stop && stop()) return LegOutcome::Stopped;
      if (state->time - leg_start >= leg_time_limit - 1e-9) return LegOutcome::LegTimedOut;
      if (!config.use_global_plan) continue;
      if (have_plan && handoff.distanceToPath(state->pose.position()) > config.replan_deviation)
        replan = true;
      if (!have_plan && state->time - last_plan_time >= config.replan_interval) replan = true;

      // Stuck: less than stuck_distance of progress over stuck_time, outside a recovery.
      history.emplace_back(state->time, state->pose.position());
      while (history.size() > 1 && state->time - history.front().first > config.stuck_time)
        history.pop_front();
      if (state->time >= recovery_until &&
          state->time - history.front().first >= config.stuck_time - 1e-9 &&
          world::distance(history.front().second, state->pose.position()) < config.stuck_distance) {
        ++out.recoveries;
        backup_until = state->time + config.recovery_backup_time;
        recovery_until = backup_until + config.recovery_rotate_time;
        history.clear();
        replan = true;
      }
      if (replan && out.replans < config.max_replans) {
        ++out.replans;
        plan(state->pose);
      }
    }
  }
};

NavigationSession::NavigationSession(GlobalPlanner& planner, LocalController& controller,
                                     NavigatorConfig config, world::Simulator& sim,
                                     std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  config.validate();
  Impl& m = *impl_;
  m.planner = &planner;
  m.controller = &controller;
  m.config = config;
  m.sim = &sim;
  const world::Scene& scene = sim.scene();
  m.radius = scene.robot.footprint.boundingRadius();
  m.keep = m.radius + config.clearance_margin;
  m.online = config.map_mode == MapMode::Unknown;
  controller.reset();
  m.state = &sim.reset(seed);
  if (m.online && config.prior_map)
    m.belief.emplace(
        mapping::OccupancyMap::fromGrid(mapping::resampleOnto(*config.prior_map, *scene.grid)));
  else if (m.online)
    m.belief.emplace(*scene.grid);
  if (config.track_obstacles) {
    m.perception.emplace(m.online ? m.belief->grid() : *scene.grid, config.perception);
    m.perceive();
  }
  if (m.online) {
    m.integrateScan();
    if (!planner.updateMap(m.belief->grid()))
      throw core::InputError("planner '" + planner.name() +
                             "' cannot plan on a map built while driving (unknown-map mode)");
  }
  m.distance.emplace(m.online ? m.belief->grid() : *scene.grid);
  m.snapshot_every =
      config.scan_snapshots > 0
          ? std::max(1, static_cast<int>(std::min(scene.time_limit / sim.config().dt, 1e9)) /
                            config.scan_snapshots / 4)
          : 0;
  m.record();
}

NavigationSession::~NavigationSession() = default;

LegOutcome NavigationSession::driveTo(const Pose2D& goal, double leg_time_limit,
                                      const std::function<bool()>& stop) {
  if (!world::isFinite(goal)) throw core::InputError("navigation goal is not finite");
  if (!(leg_time_limit > 0.0))
    throw core::InputError("leg time limit must be positive, got " +
                           std::to_string(leg_time_limit));
  return impl_->driveTo(goal, leg_time_limit, stop);
}

const world::StepResult& NavigationSession::state() const {
  return *impl_->state;
}
const mapping::OccupancyMap* NavigationSession::belief() const {
  return impl_->belief ? &*impl_->belief : nullptr;
}
bool NavigationSession::episodeOver() const {
  return impl_->episodeOver();
}
const NavigationResult& NavigationSession::result() const {
  return impl_->out;
}

NavigationResult NavigationSession::finish() {
  Impl& m = *impl_;
  m.out.reached_goal = m.state->reached_goal;
  m.out.timed_out = m.state->timed_out && !m.state->reached_goal;
  m.out.collisions = m.state->collisions;
  if (m.online) m.out.belief = m.belief->toGrid();
  m.out.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - m.wall0).count();
  return std::move(m.out);
}

Navigator::Navigator(GlobalPlanner& planner, LocalController& controller, NavigatorConfig config)
    : planner_(&planner), controller_(&controller), config_(config) {
  config_.validate();
}

NavigationResult Navigator::run(world::Simulator& sim, std::uint64_t seed) {
  NavigationSession session(*planner_, *controller_, config_, sim, seed);
  session.driveTo(sim.scene().goal);
  return session.finish();
}

}  // namespace hybridnav::planning
