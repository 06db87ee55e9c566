#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/compose/navigation_runs.hpp"
#include "hybridnav/planning/explorer.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::compose {

/// \brief The disc robot's policy of record (TD3): the clean-trained one of the shipped pair
/// (the navigator fills dead beams from its map, so damage reaches it only with
/// fill_dead_beams off).
inline constexpr const char* kShippedPolicy = "data/policies/td3_clean.safetensors";
/// \brief The Jackal's policy of record (TD3, Conv1d encoder, trained among people): what
/// `policy` and `td3` load with the jackal profile.
inline constexpr const char* kShippedJackalPolicy = "data/policies/td3_jackal.safetensors";
/// \brief The Jackal's PPO policy (Conv1d encoder): what `ppo` loads with the jackal profile.
inline constexpr const char* kShippedJackalPpoPolicy = "data/policies/ppo_jackal_conv.safetensors";

/// \brief The policy a learned controller loads when MethodSpec::policy is empty.
///
/// `policy` (the learned policy in the file, whatever trained it) takes the robot's policy of
/// record; `td3` / `e2e-td3` the robot's TD3 policy; `ppo` the robot's PPO policy. Throws
/// InputError when no shipped policy fits (PPO for the disc robot).
std::filesystem::path defaultPolicy(const std::string& robot,
                                    const std::string& controller = "policy");

struct MethodSpec;

/// \brief Where a run's learned policy came from: its file, the algorithm that trained it
/// (from the file's metadata) and the SHA-256 of its bytes, for every run's JSON and table.
struct PolicyProvenance {
  std::filesystem::path file;  ///< as resolved (a data file found where it was looked for)
  std::string algorithm;       ///< "td3", "ppo", "appo" or "" when the file does not say
  std::string sha256;          ///< lower-case hex
};

/// \brief The policy a method's learned controller runs; nullopt for classical controllers.
std::optional<PolicyProvenance> policyProvenance(const MethodSpec& spec);

/// \brief A navigation method as a value: global planner, local controller (with its policy),
/// sensor damage, map mode, dead-beam repair, waypoint rule, safety filter and robot.
///
/// Its member defaults are the one table of method defaults: the command line (navigate,
/// explore, soak, the studies), Python's Navigator and the examples read them from here, so
/// every entry point drives the same method unless told otherwise.
struct MethodSpec {
  /// \brief A name of the planner registry; every entry point (navigate, explore, soak, plan,
  /// the studies, Python's Navigator and plan, the examples) starts from this default.
  std::string planner = planning::kDefaultPlanner;
  std::string controller = "policy";  ///< a name of controllerNames()
  /// \brief The learned controllers' file; empty: defaultPolicy(robot, controller).
  std::filesystem::path policy;
  std::string corruption;  ///< sensor damage spec; "" clean
  planning::MapMode map = planning::MapMode::Known;
  /// \brief With map Unknown: the starting belief (planning::NavigatorConfig::prior_map).
  std::shared_ptr<const world::OccupancyGrid> prior_map;
  bool fill_dead_beams = true;  ///< dead beams filled from the map before control
  bool track_obstacles = true;  ///< track what the map lacks (planning::NavigatorConfig)
  std::optional<planning::WaypointConfig> waypoints;  ///< default: the controller's own
  double margin = 0.15;                               ///< planned paths keep radius + this free (m)
  bool safety_filter = false;  ///< planning::SafetyFilter around the controller
  std::string robot;           ///< a robot profile; "" keeps the scene's robot
  /// \brief Throws InputError naming the field on an unknown name or a bad value.
  void validate() const;
};

/// \brief A controller with what a method needs to know about it.
struct ControllerChoice {
  std::unique_ptr<planning::LocalController> controller;
  planning::WaypointConfig waypoints{0.5, 0.4};  ///< the handoff it was made for
  bool uses_global_plan = true;                  ///< false: end-to-end, straight at the goal
};

/// \brief Makes a controller of `spec.controller` for `scene` (whose robot and LiDAR it may
/// read); InputError when the scene does not fit it (e.g. a policy trained for another LiDAR).
using ControllerFactory =
    std::function<ControllerChoice(const world::Scene& scene, const MethodSpec& spec)>;

/// \brief Adds a controller under `name` (or replaces one), so that navigate, the studies and
/// library users reach it by name like a built-in one.
void registerController(const std::string& name, ControllerFactory factory);
/// \brief Registered names: policy (the learned policy in the file tracking the waypoints,
/// whatever trained it), td3 and ppo (the same, refusing a file of the other algorithm),
/// e2e-td3 (a TD3 policy driving straight at the goal), pure-pursuit, dwa, then the added ones.
std::vector<std::string> controllerNames();
/// \brief The controller of spec for the scene, inside a SafetyFilter when spec asks for one.
ControllerChoice makeController(const MethodSpec& spec, const world::Scene& scene);

/// \brief The navigator settings of a method with its controller: map mode and starting
/// belief, global plan or not, waypoint rule, clearance margin, dead-beam repair, tracking.
/// runNavigation and every other driver of a method (soak's legs, a NavigationSession of your
/// own) take them from here.
planning::NavigatorConfig navigatorConfig(const MethodSpec& spec, const ControllerChoice& choice);

/// \brief The planner options of a method's run: unknown space free with the unknown map, the
/// run's seed.
planning::PlannerOptions plannerOptions(const MethodSpec& spec, std::uint64_t seed);

/// \brief One scene of a set of runs and the seed of its run.
struct NavigationScene {
  world::Scene scene;
  std::uint64_t seed = 0;
};

/// \brief What one run produced, for callers that draw or save it.
using RunObserver =
    std::function<void(std::size_t index, const world::Scene& scene,
                       const planning::NavigationResult& result, const RunRow& row)>;

/// \brief The scene as the method drives it (the robot profile applied).
world::Scene prepareScene(world::Scene scene, const MethodSpec& spec);

/// \brief Most threads runNavigation drives scenes on.
inline constexpr std::size_t kMaxNavigationJobs = 256;

/// \brief Drives every scene with the method (plan on the robot's map, track the waypoints,
/// score what it drove with FCL) and returns the scored rows in scene order; `observer` sees
/// each run as it ends (one call at a time, from the thread that drove it). With `jobs` > 1
/// the scenes are driven on that many threads; every run depends only on its scene and seed,
/// so the rows are the same for any `jobs` (wall times aside). The first error stops the
/// runs and is rethrown.
std::vector<RunRow> runNavigation(const std::vector<NavigationScene>& scenes,
                                  const MethodSpec& spec, const RunObserver& observer = {},
                                  std::size_t jobs = 1);

/// \brief One frontier exploration of a scene whose map the robot does not know, and the
/// score of what it drove.
struct ExplorationRun {
  planning::ExplorationResult result;
  world::TrajectoryScore score;
};

/// \brief Explores `scene` with spec's planner (on the belief, unknown space free),
/// controller, policy and sensor damage (map mode is always unknown); InputError when the
/// controller ignores global plans (exploration needs one) or spec is invalid.
ExplorationRun runExploration(const world::Scene& scene, const MethodSpec& spec,
                              std::uint64_t seed);

}  // namespace hybridnav::compose
