// NavEnv's Tasks mode: fixed start/target situations in one layout, hard starts, and obstacles
// the global plan does not know.
#include <algorithm>
#include <cmath>
#include <string>

#include "envs/nav_env_pool.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/planning/waypoint_handoff.hpp"
#include "hybridnav/world/generators.hpp"

namespace hybridnav::learning {
namespace {

using core::InputError;

std::string where(std::size_t k, const NavTask& t) {
  return "env.goals.tasks[" + std::to_string(k) + "]" + (t.name.empty() ? "" : " (" + t.name + ")");
}

std::string point(world::Vec2 p) {
  return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
}

/// The component of the free cell at `at`, or -1 when the robot does not fit there.
int componentAt(const world::OccupancyGrid& g, const std::vector<int>& component, world::Vec2 at) {
  const auto c = g.cellAt(at);
  return c ? component[g.index(c->i, c->j)] : -1;
}

/// Marks the cells a disc touches as occupied (for the passability check only).
void stampDisc(world::OccupancyGrid& grid, world::Vec2 c, double r) {
  const world::CellIndex lo = grid.cellAtUnchecked(c - world::Vec2{r, r});
  const world::CellIndex hi = grid.cellAtUnchecked(c + world::Vec2{r, r});
  for (int j = std::max(0, lo.j); j <= std::min(grid.height() - 1, hi.j); ++j)
    for (int i = std::max(0, lo.i); i <= std::min(grid.width() - 1, hi.i); ++i)
      if (world::distance(grid.cellCenter(i, j), c) <= r + 0.5 * grid.resolution())
        grid.set(i, j, world::CellState::Occupied);
}

}  // namespace

void UnseenObstacles::validate() const {
  if (count < 0 || count > 64)
    throw InputError("env.unseen_obstacles.count must be in [0, 64], got " + std::to_string(count));
  if (!(min_radius > 0.0 && max_radius >= min_radius && max_radius <= 5.0))
    throw InputError("env.unseen_obstacles: need 0 < min_radius <= max_radius <= 5 m");
  if (!(keep_clear >= 0.0 && std::isfinite(keep_clear)))
    throw InputError("env.unseen_obstacles.keep_clear must be finite and >= 0");
}

void NavEnv::checkTasks() const {
  if (config_.tasks.empty()) throw InputError("env.goals.tasks: the tasks mode needs tasks");
  if (pools_.size() != 1 || pools_.front().size() != 1)
    throw InputError(
        "env.goals.mode tasks: exactly one stage with one scene is needed (tasks "
        "name coordinates of one layout)");
  const Pooled& p = *pools_.front().front();
  for (std::size_t k = 0; k < config_.tasks.size(); ++k) {
    const NavTask& t = config_.tasks[k];
    const int goal = componentAt(*p.scene.grid, p.component, t.goal);
    if (goal < 0)
      throw InputError(where(k, t) + ": the goal " + point(t.goal) + " has no room for the robot");
    for (const auto& [start, what] :
         {std::pair{std::optional(t.start), "start"}, std::pair{t.hard_start, "hard_start"}}) {
      if (!start) continue;
      const int c = componentAt(*p.scene.grid, p.component, start->position());
      if (c < 0)
        throw InputError(where(k, t) + ": the " + what + " " + point(start->position()) +
                         " has no room for the robot");
      if (c != goal)
        throw InputError(where(k, t) + ": the goal cannot be reached from the " + what);
    }
  }
}

std::optional<NavEnv::Draw> NavEnv::drawTask(core::Rng& rng) {
  Pooled& p = *pools_.front().front();
  const int k =
      config_.task >= 0 ? config_.task : static_cast<int>(rng.uniformIndex(config_.tasks.size()));
  const NavTask& task = config_.tasks[static_cast<std::size_t>(k)];
  const world::Pose2D base = config_.hard_starts && task.hard_start ? *task.hard_start : task.start;
  const int goal_component = componentAt(*p.scene.grid, p.component, task.goal);
  Draw draw;
  draw.pool = &p;
  draw.start = base;
  for (int attempt = 0; config_.start_jitter > 0.0; ++attempt) {
    if (attempt >= 100) return std::nullopt;
    const double r = config_.start_jitter * std::sqrt(rng.uniform(0.0, 1.0));
    const double a = rng.uniform(-world::kPi, world::kPi);
    const world::Vec2 at = base.position() + world::Vec2{r * std::cos(a), r * std::sin(a)};
    if (componentAt(*p.scene.grid, p.component, at) == goal_component) {
      draw.start.x = at.x;
      draw.start.y = at.y;
      break;
    }
  }
  if (config_.yaw_jitter > 0.0)
    draw.start.theta =
        world::wrapAngle(base.theta + rng.uniform(-config_.yaw_jitter, config_.yaw_jitter));
  draw.goal = {task.goal.x, task.goal.y, 0.0};
  draw.path = {draw.start, draw.goal};
  if (config_.local_target == LocalTarget::Path || config_.unseen.count > 0) {
    planning::PlanRequest request;
    request.robot_radius = p.scene.robot.footprint.boundingRadius();
    const planning::PlanResult plan = p.planner->plan(draw.start, draw.goal, request);
    if (!plan.solved()) return std::nullopt;
    draw.path = plan.path;
  }
  if (config_.local_target == LocalTarget::Path) {
    draw.spacing = config_.waypoint_spacing;
  } else {
    draw.path = {draw.start, draw.goal};  // end to end: the goal is the only target
  }
  current_task_ = k;
  return draw;
}

/// Discs along the episode's global path (which is planned without them), then the layout's
/// simulator is rebuilt with them; redrawn until the task stays passable.
void NavEnv::placeUnseenObstacles(Draw& draw, core::Rng& rng) {
  Pooled& p = *draw.pool;
  planning::PlanRequest request;
  const double radius = p.scene.robot.footprint.boundingRadius();
  request.robot_radius = radius;
  const planning::PlanResult plan = p.planner->plan(draw.start, draw.goal, request);
  if (!plan.solved()) return;
  // The path resampled every 5 cm, without the stretches near start and goal.
  std::vector<world::Vec2> along;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const world::Vec2 a = plan.path[i - 1].position(), b = plan.path[i].position();
    const int n = std::max(1, static_cast<int>(world::distance(a, b) / 0.05));
    for (int k = 0; k < n; ++k) {
      const world::Vec2 q = a + (b - a) * (double(k) / n);
      if (world::distance(q, draw.start.position()) > config_.unseen.keep_clear &&
          world::distance(q, draw.goal.position()) > config_.unseen.keep_clear)
        along.push_back(q);
    }
  }
  std::vector<world::Shape> shapes = p.shapes;
  for (int attempt = 0; attempt < 50 && !along.empty(); ++attempt) {
    std::vector<world::Shape> trial = p.shapes;
    world::OccupancyGrid grid = *p.scene.grid;
    for (int o = 0; o < config_.unseen.count; ++o) {
      const world::Vec2 on = along[rng.uniformIndex(along.size())];
      const double r = rng.uniform(config_.unseen.min_radius, config_.unseen.max_radius);
      const double side = rng.uniform(-0.3, 0.3);  // beside the path, not always on it
      const double a = rng.uniform(-world::kPi, world::kPi);
      const world::Vec2 c = on + world::Vec2{side * std::cos(a), side * std::sin(a)};
      trial.push_back(world::Circle{c, r});
      stampDisc(grid, c, r);
    }
    if (world::connected(grid, draw.start.position(), draw.goal.position(), radius)) {
      shapes = std::move(trial);
      break;
    }
  }
  world::Scene scene = p.scene;
  scene.shapes = std::move(shapes);
  p.sim = std::make_unique<world::Simulator>(std::move(scene), p.sim_config);
}

}  // namespace hybridnav::learning
