// The composition layer: methods as values, the controller registry, runs over scenes.
#include "hybridnav/compose/navigation_method.hpp"

#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include <openssl/sha.h>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/observation.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/policy_controller.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "hybridnav/planning/limits.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/planning/safety_filter.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/robot_profile.hpp"

namespace hybridnav::compose {
namespace {

using core::InputError;

/// The file a learned controller of `spec` reads.
std::filesystem::path policyFile(const MethodSpec& spec) {
  return spec.policy.empty() ? defaultPolicy(spec.robot, spec.controller) : spec.policy;
}

/// A learned policy behind the controller contract; the policy file is read per call (cheap
/// next to a run) so that factories stay stateless. `algorithm` ("" for any) is the one the
/// controller's name promises: a file trained otherwise is refused.
ControllerChoice learned(const world::Scene& scene, const MethodSpec& spec,
                         const std::string& algorithm, bool end_to_end) {
  const learning::LoadedPolicy policy = learning::loadPolicy(policyFile(spec));
  const std::string trained_by = policy.algorithm();
  const bool fits =
      algorithm.empty() || trained_by == algorithm || (algorithm == "ppo" && trained_by == "appo");
  if (!fits)
    throw InputError(
        "controller " + core::quote(spec.controller) + " runs " + algorithm + " policies, but " +
        policy.source + " was trained with " +
        (trained_by.empty() ? std::string("an algorithm it does not name") : trained_by) +
        " (use --controller policy for any learned policy)");
  const learning::NavSpec nav = learning::NavSpec::fromJson(policy.spec_json);
  nav.requireSensor(scene.lidar);
  ControllerChoice c;
  c.controller = std::make_unique<learning::PolicyController>(policy.actor, nav, spec.controller);
  // The handoff the policy was trained to track; local-goal policies get goals 1.5 m apart.
  const auto trained = policy.waypoints();
  c.waypoints = trained ? planning::WaypointConfig{trained->first, trained->second}
                        : planning::WaypointConfig{1.5, 0.6};
  c.uses_global_plan = !end_to_end;
  return c;
}

struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, ControllerFactory>> entries;
  Registry() {
    entries.emplace_back("policy", [](const world::Scene& s, const MethodSpec& m) {
      return learned(s, m, "", false);
    });
    entries.emplace_back("td3", [](const world::Scene& s, const MethodSpec& m) {
      return learned(s, m, "td3", false);
    });
    entries.emplace_back("ppo", [](const world::Scene& s, const MethodSpec& m) {
      return learned(s, m, "ppo", false);
    });
    entries.emplace_back("e2e-td3", [](const world::Scene& s, const MethodSpec& m) {
      return learned(s, m, "td3", true);
    });
    entries.emplace_back("pure-pursuit", [](const world::Scene& s, const MethodSpec&) {
      planning::PurePursuitConfig c;
      c.v_max = s.robot.limits.v_max;
      c.w_max = s.robot.limits.w_max;
      return ControllerChoice{std::make_unique<planning::PurePursuit>(c), {0.5, 0.4}, true};
    });
    entries.emplace_back("dwa", [](const world::Scene& s, const MethodSpec&) {
      planning::DwaConfig c;
      c.limits = s.robot.limits;
      c.robot_radius = s.robot.footprint.boundingRadius();
      return ControllerChoice{std::make_unique<planning::Dwa>(c), {0.5, 0.4}, true};
    });
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

ControllerFactory factoryOf(const std::string& name) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (const auto& [n, f] : r.entries)
    if (n == name) return f;
  return {};
}

bool learnedController(const std::string& name) {
  return name == "policy" || name == "td3" || name == "ppo" || name == "e2e-td3";
}

std::string sha256Hex(const std::filesystem::path& file) {
  // loadPolicy has read it already, within the same limit.
  const std::string bytes = core::readFile(file, nn::SafeTensors::kMaxFileBytes);
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char b : digest) {
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}

}  // namespace

std::filesystem::path defaultPolicy(const std::string& robot, const std::string& controller) {
  const bool jackal = robot == "jackal";
  if (controller == "td3" || controller == "e2e-td3")
    return jackal ? kShippedJackalPolicy : kShippedPolicy;
  if (controller == "ppo") {
    if (!jackal)
      throw InputError("controller 'ppo': no PPO policy is shipped for the " +
                       (robot.empty() ? std::string("scene's") : core::quote(robot)) +
                       " robot; give --policy FILE");
    return kShippedJackalPpoPolicy;
  }
  return jackal ? kShippedJackalPolicy : kShippedPolicy;
}

std::optional<PolicyProvenance> policyProvenance(const MethodSpec& spec) {
  if (!learnedController(spec.controller)) return std::nullopt;
  const learning::LoadedPolicy policy = learning::loadPolicy(policyFile(spec));
  return PolicyProvenance{policy.source, policy.algorithm(), sha256Hex(policy.source)};
}

void registerController(const std::string& name, ControllerFactory factory) {
  if (name.empty() || !factory) throw InputError("registerController: a name and a factory");
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (auto& [n, f] : r.entries)
    if (n == name) {
      f = std::move(factory);
      return;
    }
  r.entries.emplace_back(name, std::move(factory));
}

std::vector<std::string> controllerNames() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.entries) names.push_back(entry.first);
  return names;
}

void MethodSpec::validate() const {
  if (!factoryOf(controller)) {
    std::string list;
    for (const auto& n : controllerNames()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("controller: unknown " + core::quote(controller) + " (valid: " + list + ")");
  }
  if (!robot.empty()) world::robotProfile(robot);  // throws listing the profiles
  if (!corruption.empty()) world::Corruption::parse(corruption);
  if (!(margin >= 0.0 && margin <= planning::kMaxClearanceMargin))
    throw InputError("margin must be in [0, " + std::to_string(planning::kMaxClearanceMargin) +
                     "] m, got " + std::to_string(margin));
  if (waypoints) waypoints->validate();
  if (prior_map && map != planning::MapMode::Unknown)
    throw InputError("prior map: a starting belief needs the unknown-map mode");
}

namespace {

/// makeController for a method already validated (runNavigation and runExploration check it
/// once for all their runs).
ControllerChoice controllerOf(const MethodSpec& spec, const world::Scene& scene) {
  ControllerChoice c = factoryOf(spec.controller)(scene, spec);
  if (spec.waypoints) c.waypoints = *spec.waypoints;
  if (spec.safety_filter)
    c.controller = std::make_unique<planning::SafetyFilter>(std::move(c.controller), scene.robot);
  return c;
}

}  // namespace

ControllerChoice makeController(const MethodSpec& spec, const world::Scene& scene) {
  spec.validate();
  return controllerOf(spec, scene);
}

world::Scene prepareScene(world::Scene scene, const MethodSpec& spec) {
  if (!spec.robot.empty())
    scene = world::withRobot(std::move(scene), world::robotProfile(spec.robot));
  return scene;
}

planning::NavigatorConfig navigatorConfig(const MethodSpec& spec, const ControllerChoice& choice) {
  planning::NavigatorConfig nav;
  nav.map_mode = spec.map;
  nav.prior_map = spec.prior_map;
  nav.use_global_plan = choice.uses_global_plan;
  nav.waypoints = choice.waypoints;
  nav.clearance_margin = spec.margin;
  nav.fill_dead_beams = spec.fill_dead_beams;
  nav.track_obstacles = spec.track_obstacles;
  return nav;
}

planning::PlannerOptions plannerOptions(const MethodSpec& spec, std::uint64_t seed) {
  planning::PlannerOptions options;
  options.unknown_is_free = spec.map == planning::MapMode::Unknown;
  options.seed = static_cast<std::uint32_t>(seed);
  return options;
}

namespace {

/// One run: the scene driven with the method and scored.
RunRow runOne(std::size_t k, const NavigationScene& item, const MethodSpec& spec,
              const RunObserver& observer, std::mutex& observer_mutex) {
  world::Scene scene = prepareScene(item.scene, spec);
  // Obstacles the map does not hold go into the true world only: the planner below plans on
  // scene.grid, the simulator and the scorer see the shapes too.
  int unseen = 0;
  if (scene.unseen_obstacles) {
    const auto extra = world::placeUnseenObstacles(scene, *scene.unseen_obstacles, item.seed);
    unseen = static_cast<int>(extra.size());
    scene.shapes.insert(scene.shapes.end(), extra.begin(), extra.end());
  }
  world::SimulatorConfig sim_config;
  sim_config.collision_mode = world::CollisionMode::StopAndCount;
  sim_config.corruption = spec.corruption;
  world::Simulator sim(scene, sim_config);
  auto planner = planning::makePlanner(spec.planner, scene.grid, plannerOptions(spec, item.seed));
  ControllerChoice choice = controllerOf(spec, scene);
  planning::Navigator navigator(*planner, *choice.controller, navigatorConfig(spec, choice));
  const planning::NavigationResult result = navigator.run(sim, item.seed);
  RunRow row = scoreRun(static_cast<int>(k), scene, result, referenceLength(scene));
  row.steps = static_cast<int>(result.twists.size());
  row.unseen_obstacles = unseen;
  if (const auto* filter = dynamic_cast<const planning::SafetyFilter*>(choice.controller.get()))
    row.filter_interventions = filter->interventions();
  if (observer) {
    const std::lock_guard lock(observer_mutex);
    observer(k, scene, result, row);
  }
  return row;
}

}  // namespace

std::vector<RunRow> runNavigation(const std::vector<NavigationScene>& scenes,
                                  const MethodSpec& spec, const RunObserver& observer,
                                  std::size_t jobs) {
  spec.validate();
  if (jobs < 1 || jobs > kMaxNavigationJobs)
    throw InputError("jobs must be in [1, " + std::to_string(kMaxNavigationJobs) + "], got " +
                     std::to_string(jobs));
  std::vector<RunRow> rows(scenes.size());
  std::mutex observer_mutex, error_mutex;
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  const auto work = [&] {
    for (std::size_t k = next++; k < scenes.size(); k = next++) {
      try {
        rows[k] = runOne(k, scenes[k], spec, observer, observer_mutex);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = scenes.size();
        return;
      }
    }
  };
  const std::size_t threads = std::min(jobs, std::max<std::size_t>(scenes.size(), 1));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::jthread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(work);
  }
  if (error) std::rethrow_exception(error);
  return rows;
}

ExplorationRun runExploration(const world::Scene& scene, const MethodSpec& spec,
                              std::uint64_t seed) {
  spec.validate();
  ControllerChoice choice = controllerOf(spec, scene);
  if (!choice.uses_global_plan)
    throw InputError("controller " + core::quote(spec.controller) +
                     " ignores the global plan; exploration needs one");
  world::SimulatorConfig sim_config;
  sim_config.collision_mode = world::CollisionMode::StopAndCount;
  sim_config.corruption = spec.corruption;
  world::Simulator sim(scene, sim_config);
  planning::PlannerOptions options;
  options.unknown_is_free = true;
  options.seed = static_cast<std::uint32_t>(seed);
  auto planner = planning::makePlanner(spec.planner, scene.grid, options);
  planning::ExplorationConfig config;
  config.navigator.waypoints = choice.waypoints;
  config.navigator.clearance_margin = spec.margin;
  config.navigator.fill_dead_beams = spec.fill_dead_beams;
  config.navigator.track_obstacles = spec.track_obstacles;
  ExplorationRun run{planning::explore(*planner, *choice.controller, sim, config, seed), {}};
  run.score = world::scoreTrajectory(scene, run.result.navigation.trajectory);
  return run;
}

}  // namespace hybridnav::compose
