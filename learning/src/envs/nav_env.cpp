#include "hybridnav/learning/envs/nav_env.hpp"

#include "envs/nav_env_pool.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/waypoint_handoff.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/simulator.hpp"

namespace hybridnav::learning {
namespace {

using core::InputError;
using world::Pose2D;

constexpr double kRadToDeg = 180.0 / world::kPi;
constexpr double kMaxDetour = 1.5;  // local goals: path length at most this x straight line

}  // namespace

RewardConfig RewardConfig::preset(const std::string& name) {
  RewardConfig r;
  if (name == "progress") return r;
  if (name == "cimurs") {
    r = RewardConfig{};
    r.success = 100.0;
    r.collision = -100.0;
    r.progress = 0.0;
    r.slack = 0.0;
    r.velocity = 0.5;
    r.turning = 0.5;
    r.obstacle = 0.5;
    r.obstacle_range = 1.0;
    return r;
  }
  if (name == "shaping") {
    r.success = 5.0;
    r.collision = -5.0;
    r.progress = 1.2;
    r.slack = 0.0;
    r.heading = 0.04;
    return r;
  }
  throw InputError("reward.preset: unknown preset " + core::quote(name) +
                   " (valid: cimurs, shaping, progress)");
}

void RewardConfig::validate() const {
  for (double v : {success, collision, timeout, progress, slack, heading, velocity, turning,
                   obstacle, obstacle_range})
    if (!std::isfinite(v)) throw InputError("reward: every weight must be finite");
  if (obstacle_range < 0.0) throw InputError("reward.obstacle_range must be >= 0");
}

void NavEnvConfig::validate() const {
  spec.validate();
  reward.validate();
  if (stages.empty()) throw InputError("env.stages: at least one stage with scenes is needed");
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const auto& s = stages[k];
    if (s.scenes.empty())
      throw InputError("env.stages[" + std::to_string(k) + "].scenes must not be empty");
    if (!(s.goal_min_distance > 0.0) || !(s.goal_max_distance >= s.goal_min_distance))
      throw InputError("env.stages[" + std::to_string(k) +
                       "]: need 0 < goal_min_distance <= goal_max_distance");
  }
  if (max_steps < 1 || max_steps > kMaxEpisodeSteps)
    throw InputError("env.max_steps must be in [1, " + std::to_string(kMaxEpisodeSteps) +
                     "] (the limit), got " + std::to_string(max_steps));
  if (scene_pool < 1 || scene_pool > kMaxScenePool)
    throw InputError("env.scene_pool must be in [1, " + std::to_string(kMaxScenePool) +
                     "] (the limit), got " + std::to_string(scene_pool));
  if (!(goal_tolerance > 0.0)) throw InputError("env.goal_tolerance must be positive");
  if (!(corruption_probability >= 0.0 && corruption_probability <= 1.0))
    throw InputError("env.corruption.probability must be in [0, 1]");
  if (corruption_probability > 0.0 && corruptions.empty())
    throw InputError("env.corruption: a probability without specs");
  if (!(path_goal_fraction >= 0.0 && path_goal_fraction <= 1.0))
    throw InputError("env.goals.path_fraction must be in [0, 1], got " +
                     std::to_string(path_goal_fraction));
  if (advance_window < 1 || advance_window > kMaxCurriculumWindow)
    throw InputError("env.curriculum.window must be in [1, " +
                     std::to_string(kMaxCurriculumWindow) + "] (the limit), got " +
                     std::to_string(advance_window));
  unseen.validate();
  if (!(start_jitter >= 0.0 && start_jitter <= 100.0) || !(yaw_jitter >= 0.0 && yaw_jitter <= 10.0))
    throw InputError("env.goals: start_jitter must be in [0, 100] m and yaw_jitter in [0, 10] rad");
  if (task < -1 || task >= static_cast<int>(tasks.size()))
    throw InputError("env.goals.task " + std::to_string(task) + " is not one of the " +
                     std::to_string(tasks.size()) + " tasks (or -1)");
  if (goal_mode == GoalMode::Tasks && tasks.empty())
    throw InputError("env.goals.mode tasks needs env.goals.tasks");
  if (tasks.size() > 1024) throw InputError("env.goals.tasks: at most 1024 tasks");
  if (!predictor.empty() && fill_dead_from_memory)
    throw InputError("env.corruption.fill: memory and a predictor exclude each other");
  if (start_stage < 0 || start_stage >= static_cast<int>(stages.size()))
    throw InputError("env: start_stage " + std::to_string(start_stage) + " is not a stage");
}

NavEnv::NavEnv(NavEnvConfig config) : config_(std::move(config)), builder_(config_.spec) {
  config_.validate();
  stage_ = config_.start_stage;
  if (!config_.predictor.empty())
    predictor_ =
        std::make_unique<SectorPredictor>(SectorPredictor::load(config_.predictor, config_.spec));
  buildPools();
  if (config_.goal_mode == GoalMode::Tasks) checkTasks();
}

NavEnv::~NavEnv() = default;

void NavEnv::buildPools() {
  std::vector<world::Corruption> none;
  core::Rng rng(config_.scene_seed);
  for (const CurriculumStage& stage : config_.stages) {
    std::vector<std::unique_ptr<Pooled>> pool;
    for (const world::LoadedScene& source : stage.scenes) {
      // Tasks name coordinates of one layout: the scene as its file draws it.
      const auto* gen = config_.goal_mode == GoalMode::Tasks
                            ? nullptr
                            : std::get_if<world::GeneratorSource>(&source.map);
      const int copies = gen ? config_.scene_pool : 1;
      for (int c = 0; c < copies; ++c) {
        auto p = std::make_unique<Pooled>();
        p->scene = gen ? world::generateScene(gen->config, rng.fork(), source.scene.robot,
                                              source.scene.lidar)
                       : source.scene;
        p->scene.name = source.scene.name;
        config_.spec.requireSensor(p->scene.lidar);
        p->scene.goal_tolerance = config_.goal_tolerance;
        p->scene.time_limit = (config_.max_steps + 10) * config_.spec.dt;
        world::SimulatorConfig sc;
        sc.dt = config_.spec.dt;
        sc.collision_mode = world::CollisionMode::EndEpisode;
        p->sim = std::make_unique<world::Simulator>(p->scene, sc);
        p->sim_config = sc;
        p->shapes = p->scene.shapes;
        const world::OccupancyGrid& g = *p->scene.grid;
        const world::OccupancyGrid fit = world::inflate(
            g, p->scene.robot.footprint.boundingRadius() + config_.start_clearance_margin);
        p->component.assign(g.cells().size(), -1);
        int label = 0;
        std::vector<std::uint32_t> stack;
        for (int j = 0; j < g.height(); ++j)
          for (int i = 0; i < g.width(); ++i) {
            if (fit.at(i, j) != world::CellState::Free || p->component[g.index(i, j)] >= 0)
              continue;
            stack.assign(1, static_cast<std::uint32_t>(g.index(i, j)));
            p->component[g.index(i, j)] = label;
            while (!stack.empty()) {
              const std::uint32_t k = stack.back();
              stack.pop_back();
              p->free_cells.push_back(k);
              const int ci = static_cast<int>(k % g.width()), cj = static_cast<int>(k / g.width());
              for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                  const int ni = ci + di, nj = cj + dj;
                  if (!g.inBounds(ni, nj) || fit.at(ni, nj) != world::CellState::Free) continue;
                  const std::size_t nk = g.index(ni, nj);
                  if (p->component[nk] >= 0) continue;
                  p->component[nk] = label;
                  stack.push_back(static_cast<std::uint32_t>(nk));
                }
            }
            ++label;
          }
        if (p->free_cells.empty())
          throw InputError("env: scene '" + p->scene.name + "' has no room for the robot");
        p->planner = std::make_unique<planning::GridPlanner>(
            p->scene.grid,
            planning::GridPlannerConfig{.algorithm = planning::GridAlgorithm::ThetaStar});
        pool.push_back(std::move(p));
      }
    }
    pools_.push_back(std::move(pool));
  }
}

const Pose2D& NavEnv::goal() const {
  return waypoints_.back();
}
const world::Simulator& NavEnv::simulator() const {
  if (!current_) throw InputError("NavEnv::simulator called before reset");
  return *current_->sim;
}

const Pose2D& NavEnv::pose() const {
  return current_->sim->state().pose;
}

double NavEnv::remainingDistance() const {
  double d = world::distance(pose().position(), waypoints_[waypoint_].position());
  for (std::size_t k = waypoint_ + 1; k < waypoints_.size(); ++k)
    d += world::distance(waypoints_[k - 1].position(), waypoints_[k].position());
  return d;
}

/// A random start and a goal at the stage's distance from it, reachable without a long detour
/// (or, for path goals, the waypoints of the Theta* path to a far one).
std::optional<NavEnv::Draw> NavEnv::drawLocal(core::Rng& rng) {
  const CurriculumStage& stage = config_.stages[static_cast<std::size_t>(stage_)];
  auto& pool = pools_[static_cast<std::size_t>(stage_)];
  Pooled& p = *pool[rng.uniformIndex(pool.size())];
  const world::OccupancyGrid& g = *p.scene.grid;
  const std::uint32_t s = p.free_cells[rng.uniformIndex(p.free_cells.size())];
  const world::Vec2 start =
      g.cellCenter(static_cast<int>(s % g.width()), static_cast<int>(s / g.width()));
  std::optional<world::Vec2> goal;
  for (int k = 0; k < 50 && !goal; ++k) {
    const double d = rng.uniform(stage.goal_min_distance, stage.goal_max_distance);
    const double a = rng.uniform(-world::kPi, world::kPi);
    const auto c = g.cellAt(start + world::Vec2{d * std::cos(a), d * std::sin(a)});
    if (c && p.component[g.index(c->i, c->j)] == p.component[s]) goal = g.cellCenter(*c);
  }
  if (!goal) return std::nullopt;
  Draw draw;
  draw.pool = &p;
  draw.start = {start.x, start.y, rng.uniform(-world::kPi, world::kPi)};
  draw.goal = {goal->x, goal->y, 0.0};
  draw.path = {draw.start, draw.goal};
  planning::PlanRequest request;
  request.robot_radius = p.scene.robot.footprint.boundingRadius();
  const planning::PlanResult plan = p.planner->plan(draw.start, draw.goal, request);
  if (!plan.solved()) return std::nullopt;
  const bool path_goal =
      config_.goal_mode == GoalMode::PathWaypoints ||
      (config_.path_goal_fraction > 0.0 && rng.bernoulli(config_.path_goal_fraction));
  if (path_goal) {
    draw.path = plan.path;
    draw.spacing = config_.waypoint_spacing;
  } else if (plan.cost > kMaxDetour * distance(start, *goal) + 0.5) {
    return std::nullopt;  // a local goal is one the robot can reach without a long detour
  }
  return draw;
}

Eigen::VectorXf NavEnv::reset(std::uint64_t seed) {
  core::Rng rng(seed);
  const CurriculumStage& stage = config_.stages[static_cast<std::size_t>(stage_)];
  std::optional<Draw> draw;
  for (int attempt = 0; !draw; ++attempt) {
    if (attempt >= 200)
      throw InputError("env: no start/goal pair found in the stage's scenes (goal distance " +
                       std::to_string(stage.goal_min_distance) + "-" +
                       std::to_string(stage.goal_max_distance) + " m)");
    draw = config_.goal_mode == GoalMode::Tasks ? drawTask(rng) : drawLocal(rng);
  }
  if (config_.unseen.count > 0) placeUnseenObstacles(*draw, rng);
  Pooled& p = *draw->pool;
  current_ = &p;
  handoff_ = planning::WaypointHandoff(draw->path, {draw->spacing, config_.waypoint_switch_radius});
  waypoints_ = handoff_.waypoints();
  waypoint_ = handoff_.currentIndex();
  corrupted_ = !config_.corruptions.empty() && rng.bernoulli(config_.corruption_probability);
  p.sim->setCorruption(corrupted_
                           ? world::Corruption::parse(
                                 config_.corruptions[rng.uniformIndex(config_.corruptions.size())])
                           : world::Corruption());
  p.sim->setGoal(draw->goal);
  p.sim->reset(rng.fork(), draw->start);
  builder_.reset();
  last_action_.setZero();
  steps_ = 0;
  last_distance_ = remainingDistance();
  if (config_.fill_dead_from_memory || predictor_ || collect_)
    memory_.emplace(*current_->scene.grid);
  else
    memory_.reset();
  return observe(current_->sim->state());
}

Eigen::VectorXf NavEnv::observe(const world::StepResult& st) {
  const Pose2D& target = waypoints_[waypoint_];
  const Pose2D& next = waypoints_[std::min(waypoint_ + 1, waypoints_.size() - 1)];
  if (!memory_) return builder_.build(st.scan, st.pose, target, next, last_action_);
  const world::LidarSpec& lidar = current_->scene.lidar;
  memory_->insert(st.pose, lidar, st.scan);
  filled_.assign(st.scan.begin(), st.scan.end());
  memory_->fill(st.pose, lidar, filled_);
  const bool damaged = std::find(st.scan.begin(), st.scan.end(), 0.0f) != st.scan.end();
  if (collect_ && damaged) {
    sample_inputs_.push_back(predictorInput(config_.spec, st.scan, filled_));
    sample_targets_.push_back(predictorTarget(config_.spec, st.clean_scan));
  }
  if (predictor_) {
    filled_.assign(st.scan.begin(), st.scan.end());
    if (damaged) {
      std::vector<float> memory_filled(st.scan.begin(), st.scan.end());
      memory_->fill(st.pose, lidar, memory_filled);
      predictor_->fill(filled_,
                       predictor_->predict(predictorInput(config_.spec, st.scan, memory_filled)));
    }
    return builder_.build(filled_, st.pose, target, next, last_action_);
  }
  if (!config_.fill_dead_from_memory)
    return builder_.build(st.scan, st.pose, target, next, last_action_);
  return builder_.build(filled_, st.pose, target, next, last_action_);
}

StepResult NavEnv::step(const Eigen::Ref<const Eigen::VectorXf>& action) {
  if (!current_) throw InputError("NavEnv::step called before reset");
  const world::Twist cmd = config_.spec.toTwist(action[0], action[1]);
  const world::StepResult& st = current_->sim->step(cmd);
  ++steps_;
  waypoint_ = handoff_.update(st.pose);  // the navigator's rule: project onto the path
  const double d = remainingDistance();
  const Pose2D& target = waypoints_[waypoint_];
  const world::Vec2 local = st.pose.inverseTransform(target.position());
  const double bearing_deg = std::abs(std::atan2(local.y, local.x)) * kRadToDeg;
  float min_range = static_cast<float>(config_.spec.lidar_max_range);
  for (float r : st.clean_scan) min_range = std::min(min_range, r);

  const RewardConfig& w = config_.reward;
  StepResult out;
  out.success = st.reached_goal;
  out.collision = st.collided;
  out.terminated = out.success || out.collision;
  out.truncated = !out.terminated && steps_ >= config_.max_steps;
  double r = w.progress * (last_distance_ - d) - w.slack - w.heading * bearing_deg +
             w.velocity * st.twist.v - w.turning * std::abs(st.twist.w) -
             w.obstacle * std::max(0.0, w.obstacle_range - static_cast<double>(min_range));
  if (out.success) r += w.success;
  if (out.collision) r += w.collision;
  if (out.truncated) r += w.timeout;
  out.reward = r;
  last_distance_ = d;
  last_action_ = action.head<2>().cwiseMax(-1.0f).cwiseMin(1.0f);
  out.obs = observe(st);
  if (out.terminated || out.truncated) recordOutcome(out.success);
  return out;
}

std::string NavEnv::persistentState() const {
  std::string state = std::to_string(stage_) + ":";
  for (std::uint8_t r : recent_) state += r ? '1' : '0';
  return state;
}

void NavEnv::restorePersistentState(const std::string& state) {
  if (state.empty()) {  // a checkpoint from before the curriculum was saved: the start
    stage_ = config_.start_stage;
    recent_.clear();
    return;
  }
  const std::size_t colon = state.find(':');
  int stage = -1;
  try {
    std::size_t used = 0;
    stage = std::stoi(state.substr(0, colon), &used);
    if (used != colon) stage = -1;
  } catch (const std::exception&) {
    stage = -1;
  }
  const std::string outcomes = colon == std::string::npos ? "" : state.substr(colon + 1);
  if (colon == std::string::npos || stage < 0 || stage >= static_cast<int>(config_.stages.size()) ||
      outcomes.find_first_not_of("01") != std::string::npos ||
      static_cast<int>(outcomes.size()) > config_.advance_window)
    throw InputError("navigation env: bad curriculum state '" + state.substr(0, 40) + "' for " +
                     std::to_string(config_.stages.size()) + " stages");
  stage_ = stage;
  recent_.assign(outcomes.begin(), outcomes.end());
  for (auto& r : recent_) r = r == '1' ? 1 : 0;
}

void NavEnv::collectPredictorSamples(bool on) {
  collect_ = on;
}

std::pair<Eigen::MatrixXf, Eigen::MatrixXf> NavEnv::takePredictorSamples() {
  const auto n = static_cast<Eigen::Index>(sample_inputs_.size());
  Eigen::MatrixXf in(3 * config_.spec.bins, n), out(config_.spec.bins, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    in.col(j) = sample_inputs_[static_cast<std::size_t>(j)];
    out.col(j) = sample_targets_[static_cast<std::size_t>(j)];
  }
  sample_inputs_.clear();
  sample_targets_.clear();
  return {std::move(in), std::move(out)};
}

std::string NavEnv::taskName(int task) const {
  if (task < 0 || task >= static_cast<int>(config_.tasks.size()))
    throw InputError("env: no task " + std::to_string(task));
  const std::string& name = config_.tasks[static_cast<std::size_t>(task)].name;
  return name.empty() ? "task " + std::to_string(task) : name;
}

void NavEnv::selectTask(int task) {
  if (task < -1 || task >= static_cast<int>(config_.tasks.size()))
    throw InputError("env: task " + std::to_string(task) + " is not one of the " +
                     std::to_string(config_.tasks.size()) + " tasks (or -1)");
  config_.task = task;
}

void NavEnv::recordOutcome(bool success) {
  recent_.push_back(success);
  if (static_cast<int>(recent_.size()) > config_.advance_window) recent_.erase(recent_.begin());
  if (!config_.advance || stage_ + 1 >= static_cast<int>(config_.stages.size()) ||
      static_cast<int>(recent_.size()) < config_.advance_window)
    return;
  const double rate =
      static_cast<double>(std::count(recent_.begin(), recent_.end(), 1)) / recent_.size();
  if (rate >= config_.advance_success_rate) {
    ++stage_;
    recent_.clear();
  }
}

}  // namespace hybridnav::learning
