#include "hybridnav/planning/navigator.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <string>

#include "hybridnav/mapping/distance_map.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::planning {
namespace {

using world::Pose2D;
using world::Twist;

void requirePositive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw world::InputError(std::string("navigator.") + field + " must be positive, got " +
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
  requirePositive(replan_deviation, "replan_deviation");
  requirePositive(stuck_distance, "stuck_distance");
  requirePositive(stuck_time, "stuck_time");
  requirePositive(replan_interval, "replan_interval");
  if (!(clearance_margin >= 0.0))
    throw world::InputError("navigator.clearance_margin must be >= 0");
  if (recovery_backup_time < 0.0 || recovery_rotate_time < 0.0)
    throw world::InputError("navigator: recovery times must be >= 0");
}

Navigator::Navigator(GlobalPlanner& planner, LocalController& controller, NavigatorConfig config)
    : planner_(&planner), controller_(&controller), config_(config) {
  config_.validate();
}

NavigationResult Navigator::run(world::Simulator& sim, std::uint64_t seed) {
  const auto wall0 = std::chrono::steady_clock::now();
  const world::Scene& scene = sim.scene();
  const double radius = scene.robot.footprint.boundingRadius();
  const double keep = radius + config_.clearance_margin;
  const bool online = config_.map_mode == MapMode::Unknown;

  NavigationResult out;
  controller_->reset();
  const world::StepResult* state = &sim.reset(seed);

  // The belief and its clearance field (for deciding when the current path became invalid).
  std::optional<mapping::OccupancyMap> belief;
  if (online) {
    belief.emplace(*scene.grid);
    belief->insertScan(state->pose, scene.lidar, state->scan);
    belief->takeChanges();
    if (!planner_->updateMap(belief->grid()))
      throw world::InputError("planner '" + planner_->name() +
                              "' cannot plan on a map built while driving (unknown-map mode)");
  }
  mapping::DistanceMap distance(online ? belief->grid() : *scene.grid);
  bool map_dirty = false, path_blocked = false;

  WaypointHandoff handoff;
  bool have_plan = false;
  double last_plan_time = -1e9;
  auto plan = [&](const Pose2D& from) {
    PlanRequest request;
    request.time_limit = config_.plan_time_limit;
    request.robot_radius = radius;
    request.clearance_margin = config_.clearance_margin;
    PlanResult r = planner_->plan(from, scene.goal, request);
    if (!r.solved() && request.clearance_margin > 0.0) {
      // A tight passage may admit the robot without the comfort margin.
      request.clearance_margin = 0.0;
      r = planner_->plan(from, scene.goal, request);
    }
    if (out.first_path.empty() && out.trajectory.empty()) out.first_plan_status = r.status;
    last_plan_time = state->time;
    if (!r.solved()) {
      // Keep tracking the old path if there is one; otherwise head straight for the goal.
      if (!have_plan) handoff = WaypointHandoff({from, scene.goal}, config_.waypoints);
      return;
    }
    if (out.first_path.empty()) out.first_path = r.path;
    out.path = r.path;
    handoff = WaypointHandoff(r.path, config_.waypoints);
    out.waypoints = handoff.waypoints();
    have_plan = true;
  };
  if (config_.use_global_plan) {
    plan(state->pose);
  } else {
    handoff = WaypointHandoff({state->pose, scene.goal}, config_.waypoints);
    out.first_plan_status = PlanStatus::Exact;
  }

  const int snapshot_every =
      config_.scan_snapshots > 0
          ? std::max(1, static_cast<int>(scene.time_limit / sim.config().dt) /
                            config_.scan_snapshots / 4)
          : 0;
  std::deque<std::pair<double, world::Vec2>> history;  // (time, position) for stuck detection
  double recovery_until = -1.0, backup_until = -1.0;
  int step = 0;
  auto record = [&] {
    out.trajectory.push_back({state->time, state->pose});
    out.twists.push_back(state->twist);
    out.agent_tracks.push_back(sim.agents());
    if (snapshot_every && step % snapshot_every == 0 &&
        static_cast<int>(out.scans.size()) < config_.scan_snapshots)
      out.scans.push_back({state->pose, state->scan});
  };
  record();

  while (!state->done) {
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
      obs.scan = state->scan;
      obs.lidar = scene.lidar;
      obs.waypoint = handoff.current();
      obs.next_waypoint = handoff.next();
      obs.goal = scene.goal;
      obs.final_waypoint = handoff.atLast();
      obs.dt = sim.config().dt;
      cmd = controller_->command(obs);
    }
    state = &sim.step(cmd);
    ++step;
    record();
    if (state->done) break;

    bool replan = false;
    if (online) {
      belief->insertScan(state->pose, scene.lidar, state->scan);
      if (const auto box = belief->takeChanges()) {
        const world::OccupancyGrid& grid = belief->grid();
        distance.update(grid, box->i0, box->j0, box->i1, box->j1);
        map_dirty = true;
        if (have_plan && !pathClear(out.path, distance, keep, 0.25 * grid.resolution()))
          path_blocked = true;
      }
      // Newly seen obstacles on the path: replan, at most once per replan interval.
      if ((path_blocked || !have_plan) && map_dirty &&
          state->time - last_plan_time >= std::min(0.5, config_.replan_interval)) {
        planner_->updateMap(belief->grid());
        map_dirty = false;
        path_blocked = false;
        replan = true;
      }
    }
    if (!config_.use_global_plan) continue;
    if (have_plan && handoff.distanceToPath(state->pose.position()) > config_.replan_deviation)
      replan = true;
    if (!have_plan && state->time - last_plan_time >= config_.replan_interval) replan = true;

    // Stuck: less than stuck_distance of progress over stuck_time, outside a recovery.
    history.emplace_back(state->time, state->pose.position());
    while (history.size() > 1 && state->time - history.front().first > config_.stuck_time)
      history.pop_front();
    if (state->time >= recovery_until &&
        state->time - history.front().first >= config_.stuck_time - 1e-9 &&
        world::distance(history.front().second, state->pose.position()) < config_.stuck_distance) {
      ++out.recoveries;
      backup_until = state->time + config_.recovery_backup_time;
      recovery_until = backup_until + config_.recovery_rotate_time;
      history.clear();
      replan = true;
    }
    if (replan && out.replans < config_.max_replans) {
      ++out.replans;
      plan(state->pose);
    }
  }
  out.reached_goal = state->reached_goal;
  out.timed_out = state->timed_out && !state->reached_goal;
  out.collisions = state->collisions;
  if (online) out.belief = belief->toGrid();
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace hybridnav::planning
