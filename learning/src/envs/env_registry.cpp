// The `env:` block of training configs: the one place that parses it.
#include "hybridnav/learning/envs/env_registry.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/nn/json.hpp"
#include "hybridnav/world/barn.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/robot_profile.hpp"

namespace hybridnav::learning {
namespace {

using core::InputError;

YAML::Node loadEnvYaml(const std::string& env_yaml) {
  try {
    return YAML::Load(env_yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("env: malformed YAML: ") + e.what());
  }
}

std::string emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

/// Whether a dead-beam fill setting asks for the scan memory ("none", "memory" or
/// "predictor", which also needs the memory).
bool fillFromMemory(const std::string& fill, const std::string& field) {
  if (fill != "none" && fill != "memory" && fill != "predictor")
    throw InputError(field + " must be none, memory or predictor, got " + core::quote(fill));
  return fill == "memory";
}

/// Offset between the training layouts' seed and the held-out evaluation layouts' seed.
constexpr std::uint64_t kEvalSceneSeedOffset = 1'000'003;

void requireKeys(const YAML::Node& node, const std::string& where,
                 const std::set<std::string>& allowed) {
  if (!node.IsMap()) throw InputError(where + " must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(where + ": unknown key " + core::quote(key) + " (valid: " + list + ")");
    }
  }
}

template <class T>
void read(const YAML::Node& node, const char* key, T& out, const std::string& where) {
  if (!node[key]) return;
  try {
    out = node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(where + "." + key + ": wrong type or value");
  }
}

/// One entry of a stage's scene list: {file: F}, {barn: DIR, worlds: SPEC} (several scenes)
/// or an inline scene.
std::vector<world::LoadedScene> sceneEntry(const YAML::Node& node,
                                           const std::filesystem::path& base,
                                           const std::string& where) {
  if (node.IsMap() && node["file"] && node.size() == 1) {
    std::filesystem::path p = node["file"].as<std::string>();
    if (p.is_relative()) p = base / p;
    return {world::loadSceneFile(p)};
  }
  if (node.IsMap() && node["barn"]) {
    requireKeys(node, where, {"barn", "worlds"});
    std::filesystem::path dir = node["barn"].as<std::string>();
    if (dir.is_relative()) dir = base / dir;
    const std::string spec = node["worlds"] ? node["worlds"].as<std::string>() : "train";
    std::vector<world::LoadedScene> out;
    for (int w : world::parseBarnWorlds(spec, where + ".worlds"))
      out.push_back({world::loadBarnScene(dir, w), world::MapFileSource{dir}});
    return out;
  }
  YAML::Emitter e;
  e << node;
  return {world::parseScene(e.c_str(), base / (where + ".yaml"))};
}

/// [x, y] or [x, y, yaw] of a task field.
std::vector<double> coordinates(const YAML::Node& n, const std::string& where, std::size_t min,
                                std::size_t max) {
  std::vector<double> v;
  try {
    v = n.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw InputError(where + " must be a list of numbers");
  }
  if (v.size() < min || v.size() > max)
    throw InputError(where + " must hold " + std::to_string(min) +
                     (min == max ? "" : " or " + std::to_string(max)) + " numbers");
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(where + " holds a value that is not finite");
  return v;
}

/// The tasks-mode fields of env.goals.
void parseTasks(const YAML::Node& g, NavEnvConfig& c) {
  read(g, "task", c.task, "env.goals");
  read(g, "start_jitter", c.start_jitter, "env.goals");
  read(g, "yaw_jitter", c.yaw_jitter, "env.goals");
  read(g, "hard_starts", c.hard_starts, "env.goals");
  std::string target = "path";
  read(g, "local_target", target, "env.goals");
  if (target != "path" && target != "goal")
    throw InputError("env.goals.local_target must be path or goal, got " + core::quote(target));
  c.local_target = target == "path" ? LocalTarget::Path : LocalTarget::Goal;
  const YAML::Node tasks = g["tasks"];
  if (!tasks) return;
  if (!tasks.IsSequence()) throw InputError("env.goals.tasks must be a list");
  if (tasks.size() > 1024) throw InputError("env.goals.tasks: at most 1024 tasks");
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const std::string where = "env.goals.tasks[" + std::to_string(k) + "]";
    requireKeys(tasks[k], where, {"name", "start", "goal", "hard_start"});
    NavTask t;
    read(tasks[k], "name", t.name, where);
    if (!tasks[k]["start"] || !tasks[k]["goal"])
      throw InputError(where + " needs a start [x, y, yaw] and a goal [x, y]");
    const auto s = coordinates(tasks[k]["start"], where + ".start", 3, 3);
    const auto q = coordinates(tasks[k]["goal"], where + ".goal", 2, 2);
    t.start = {s[0], s[1], s[2]};
    t.goal = {q[0], q[1]};
    if (tasks[k]["hard_start"]) {
      const auto h = coordinates(tasks[k]["hard_start"], where + ".hard_start", 3, 3);
      t.hard_start = world::Pose2D{h[0], h[1], h[2]};
    }
    c.tasks.push_back(std::move(t));
  }
}

/// The env.observation block into `spec`; bins and frames are bounded before anything is sized
/// by them.
void readObservation(const YAML::Node& env, NavSpec& spec) {
  const YAML::Node o = env["observation"];
  if (!o) return;
  requireKeys(
      o, "env.observation",
      {"bins", "frames", "damaged", "next_waypoint", "last_action", "range_scale", "goal_scale"});
  read(o, "bins", spec.bins, "env.observation");
  read(o, "frames", spec.frames, "env.observation");
  if (spec.bins < 1 || spec.bins > world::kMaxLidarBeams)
    throw InputError("env.observation.bins must be in [1, " +
                     std::to_string(world::kMaxLidarBeams) + "] (the limit), got " +
                     std::to_string(spec.bins));
  if (spec.frames < 1 || spec.frames > kMaxFrames)
    throw InputError("env.observation.frames must be in [1, " + std::to_string(kMaxFrames) +
                     "] (the limit), got " + std::to_string(spec.frames));
  std::string damaged = "zero";
  read(o, "damaged", damaged, "env.observation");
  if (damaged != "zero" && damaged != "mask")
    throw InputError("env.observation.damaged must be zero or mask, got " + core::quote(damaged));
  spec.damaged = damaged == "zero" ? DamagedBeams::Zero : DamagedBeams::Mask;
  read(o, "next_waypoint", spec.next_waypoint, "env.observation");
  read(o, "last_action", spec.last_action, "env.observation");
  read(o, "range_scale", spec.range_scale, "env.observation");
  read(o, "goal_scale", spec.goal_scale, "env.observation");
}

/// env.action: the action bounds and the control period.
void parseAction(const YAML::Node& a, NavEnvConfig& c) {
  requireKeys(a, "env.action", {"v_max", "w_max", "reverse", "dt"});
  read(a, "v_max", c.spec.v_max, "env.action");
  read(a, "w_max", c.spec.w_max, "env.action");
  read(a, "reverse", c.spec.reverse, "env.action");
  read(a, "dt", c.spec.dt, "env.action");
}

/// env.reward: a preset and the terms that replace its values.
void parseReward(const YAML::Node& r, NavEnvConfig& c) {
  requireKeys(r, "env.reward",
              {"preset", "success", "collision", "timeout", "progress", "slack", "heading",
               "velocity", "turning", "obstacle", "obstacle_range"});
  std::string preset = "progress";
  read(r, "preset", preset, "env.reward");
  c.reward = RewardConfig::preset(preset);
  for (auto [key, field] :
       {std::pair{"success", &c.reward.success}, std::pair{"collision", &c.reward.collision},
        std::pair{"timeout", &c.reward.timeout}, std::pair{"progress", &c.reward.progress},
        std::pair{"slack", &c.reward.slack}, std::pair{"heading", &c.reward.heading},
        std::pair{"velocity", &c.reward.velocity}, std::pair{"turning", &c.reward.turning},
        std::pair{"obstacle", &c.reward.obstacle},
        std::pair{"obstacle_range", &c.reward.obstacle_range}})
    read(r, key, *field, "env.reward");
}

/// env.goals: how goals are chosen (random local, path waypoints or tasks) and reached.
void parseGoals(const YAML::Node& g, NavEnvConfig& c) {
  requireKeys(g, "env.goals",
              {"mode", "path_fraction", "spacing", "switch_radius", "tolerance", "clearance_margin",
               "tasks", "task", "start_jitter", "yaw_jitter", "hard_starts", "local_target"});
  std::string mode = "random_local";
  read(g, "mode", mode, "env.goals");
  if (mode != "random_local" && mode != "path_waypoints" && mode != "tasks")
    throw InputError("env.goals.mode must be random_local, path_waypoints or tasks, got " +
                     core::quote(mode));
  c.goal_mode = mode == "random_local"     ? GoalMode::RandomLocal
                : mode == "path_waypoints" ? GoalMode::PathWaypoints
                                           : GoalMode::Tasks;
  parseTasks(g, c);
  read(g, "path_fraction", c.path_goal_fraction, "env.goals");
  read(g, "spacing", c.waypoint_spacing, "env.goals");
  read(g, "switch_radius", c.waypoint_switch_radius, "env.goals");
  read(g, "tolerance", c.goal_tolerance, "env.goals");
  read(g, "clearance_margin", c.start_clearance_margin, "env.goals");
}

/// env.corruption: per-episode sensor damage and how dead beams are filled.
void parseCorruption(const YAML::Node& k, NavEnvConfig& c, const std::filesystem::path& base) {
  requireKeys(k, "env.corruption", {"probability", "specs", "fill", "predictor"});
  read(k, "probability", c.corruption_probability, "env.corruption");
  std::string fill = "none";
  read(k, "fill", fill, "env.corruption");
  c.fill_dead_from_memory = fillFromMemory(fill, "env.corruption.fill");
  std::string predictor;
  read(k, "predictor", predictor, "env.corruption");
  if ((fill == "predictor") != !predictor.empty())
    throw InputError("env.corruption: fill predictor and a predictor file go together");
  if (!predictor.empty())
    c.predictor = std::filesystem::path(predictor).is_relative() ? base / predictor
                                                                 : std::filesystem::path(predictor);
  read(k, "specs", c.corruptions, "env.corruption");
  for (const auto& spec : c.corruptions) world::Corruption::parse(spec);  // fail early
}

/// env.stages: the curriculum's stages, each with its goal distances and scenes.
void parseStages(const YAML::Node& env, NavEnvConfig& c, const std::filesystem::path& base) {
  const YAML::Node stages = env["stages"];
  if (!stages || !stages.IsSequence() || stages.size() == 0)
    throw InputError("env.stages: a list of stages with scenes is required");
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const std::string where = "env.stages[" + std::to_string(k) + "]";
    requireKeys(stages[k], where, {"goal_min_distance", "goal_max_distance", "scenes"});
    CurriculumStage s;
    read(stages[k], "goal_min_distance", s.goal_min_distance, where);
    read(stages[k], "goal_max_distance", s.goal_max_distance, where);
    const YAML::Node scenes = stages[k]["scenes"];
    if (!scenes || !scenes.IsSequence()) throw InputError(where + ".scenes must be a list");
    for (std::size_t j = 0; j < scenes.size(); ++j)
      for (auto& scene : sceneEntry(scenes[j], base, where + ".scenes[" + std::to_string(j) + "]"))
        s.scenes.push_back(std::move(scene));
    c.stages.push_back(std::move(s));
  }
}

NavEnvConfig parseNav(const YAML::Node& env, const std::filesystem::path& base) {
  requireKeys(env, "env",
              {"type", "observation", "action", "reward", "goals", "max_steps", "scene_pool",
               "scene_seed", "corruption", "curriculum", "stages", "unseen_obstacles", "robot"});
  NavEnvConfig c;
  readObservation(env, c.spec);
  if (const YAML::Node a = env["action"]) parseAction(a, c);
  if (const YAML::Node r = env["reward"]) parseReward(r, c);
  if (const YAML::Node g = env["goals"]) parseGoals(g, c);
  if (const YAML::Node u = env["unseen_obstacles"]) {
    requireKeys(u, "env.unseen_obstacles", {"count", "min_radius", "max_radius", "keep_clear"});
    read(u, "count", c.unseen.count, "env.unseen_obstacles");
    read(u, "min_radius", c.unseen.min_radius, "env.unseen_obstacles");
    read(u, "max_radius", c.unseen.max_radius, "env.unseen_obstacles");
    read(u, "keep_clear", c.unseen.keep_clear, "env.unseen_obstacles");
  }
  read(env, "max_steps", c.max_steps, "env");
  read(env, "scene_pool", c.scene_pool, "env");
  read(env, "scene_seed", c.scene_seed, "env");
  if (const YAML::Node k = env["corruption"]) parseCorruption(k, c, base);
  if (const YAML::Node k = env["curriculum"]) {
    requireKeys(k, "env.curriculum", {"advance_success_rate", "window"});
    read(k, "advance_success_rate", c.advance_success_rate, "env.curriculum");
    read(k, "window", c.advance_window, "env.curriculum");
  }
  parseStages(env, c, base);
  // env.robot: every scene is driven by that profile's robot with its LiDAR.
  if (const YAML::Node r = env["robot"]) {
    std::string name;
    read(env, "robot", name, "env");
    const world::RobotProfile& profile = world::robotProfile(name);
    for (CurriculumStage& stage : c.stages)
      for (world::LoadedScene& scene : stage.scenes)
        scene.scene = world::withRobot(std::move(scene.scene), profile);
  }
  // The policy's sensor is the first scene's; every other scene must match it.
  const world::LidarSpec& lidar = c.stages.front().scenes.front().scene.lidar;
  c.spec.lidar_beams = lidar.beams;
  c.spec.lidar_fov = lidar.fov;
  c.spec.lidar_max_range = lidar.max_range;
  c.validate();
  return c;
}

}  // namespace

std::string withCorruption(const std::string& env_yaml, const std::string& spec) {
  YAML::Node node = loadEnvYaml(env_yaml);
  // The config's fill setting stays: it is part of the robot, not of the damage.
  const YAML::Node old = node["corruption"];
  const std::string fill = old && old["fill"] ? old["fill"].as<std::string>() : "none";
  if (spec.empty() || spec == "none") {
    node.remove("corruption");
  } else {
    world::Corruption::parse(spec);  // a bad spec fails here, naming the token
    YAML::Node c;
    c["probability"] = 1.0;
    c["specs"].push_back(spec);
    c["fill"] = fill;
    node["corruption"] = c;
  }
  return emit(node);
}

std::string withDeadBeamFill(const std::string& env_yaml, const std::string& fill,
                             const std::string& predictor) {
  fillFromMemory(fill, "dead-beam fill");
  if ((fill == "predictor") != !predictor.empty())
    throw InputError("dead-beam fill: predictor and a predictor file go together");
  YAML::Node node = loadEnvYaml(env_yaml);
  node["corruption"]["fill"] = fill;
  if (predictor.empty())
    node["corruption"].remove("predictor");
  else
    node["corruption"]["predictor"] = std::filesystem::absolute(predictor).string();
  return emit(node);
}

namespace {

YAML::Node mergedNode(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? mergedNode(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

}  // namespace

std::string mergeYaml(const std::string& base, const std::string& over, const std::string& where) {
  YAML::Node b, o;
  try {
    b = YAML::Load(base);
    o = YAML::Load(over);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": malformed YAML: " + e.what());
  }
  return emit(mergedNode(b, o));
}

NavEnvConfig parseNavEnvConfig(const std::string& env_yaml, const std::filesystem::path& base_dir) {
  YAML::Node node = loadEnvYaml(env_yaml);
  return parseNav(node, base_dir);
}

std::string environmentType(const std::string& env_yaml) {
  const YAML::Node node = loadEnvYaml(env_yaml);
  return node["type"] ? node["type"].as<std::string>() : "";
}

NavEnvConfig evaluationConfig(NavEnvConfig config) {
  config.scene_seed += kEvalSceneSeedOffset;
  config.start_stage = static_cast<int>(config.stages.size()) - 1;  // the full task, held
  config.advance = false;
  config.path_goal_fraction = 0.0;  // held out: local goals
  return config;
}

EnvironmentHandle makeEnvironment(const std::string& env_yaml,
                                  const std::filesystem::path& base_dir) {
  YAML::Node node = loadEnvYaml(env_yaml);
  const std::string type = node["type"] ? node["type"].as<std::string>() : "";
  EnvironmentHandle h;
  if (type == "pendulum") {
    h.train = std::make_unique<PendulumEnv>();
    h.eval = std::make_unique<PendulumEnv>();
    h.make_train = [] { return std::make_unique<PendulumEnv>(); };
    h.spec_json = R"({"env":"pendulum","observation_dim":3,"action_dim":1})";
    return h;
  }
  if (type == "navigation") {
    NavEnvConfig config = parseNav(node, base_dir);
    h.spec_json = config.spec.toJson();
    NavEnvConfig eval = evaluationConfig(config);
    h.make_train = [config] { return std::make_unique<NavEnv>(config); };
    const bool paths =
        config.goal_mode == GoalMode::PathWaypoints ||
        (config.goal_mode == GoalMode::Tasks && config.local_target == LocalTarget::Path) ||
        config.path_goal_fraction > 0.0;
    if (paths)
      h.waypoints_json = "{\"spacing\":" + nn::jsonNumber(config.waypoint_spacing) +
                         ",\"switch_radius\":" + nn::jsonNumber(config.waypoint_switch_radius) +
                         "}";
    h.train = std::make_unique<NavEnv>(std::move(config));
    h.eval = std::make_unique<NavEnv>(std::move(eval));
    return h;
  }
  throw InputError("env.type: unknown environment " + core::quote(type) +
                   " (valid: pendulum, navigation)");
}

EnvironmentDims environmentDims(const std::string& env_yaml) {
  const YAML::Node node = loadEnvYaml(env_yaml);
  const std::string type = node["type"] ? node["type"].as<std::string>() : "";
  if (type == "pendulum") return {3, 1};
  if (type == "navigation") {
    NavSpec spec;
    readObservation(node, spec);
    return {spec.observationDim(), spec.actionDim()};
  }
  throw InputError("env.type: unknown environment " + core::quote(type) +
                   " (valid: pendulum, navigation)");
}

}  // namespace hybridnav::learning
