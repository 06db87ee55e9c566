#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/envs/environment.hpp"
#include "hybridnav/learning/envs/observation.hpp"
#include "hybridnav/learning/envs/sector_predictor.hpp"
#include "hybridnav/mapping/scan_repair.hpp"
#include "hybridnav/planning/waypoint_handoff.hpp"
#include "hybridnav/world/scene.hpp"
#include "hybridnav/world/scene_io.hpp"

namespace hybridnav::world {
struct StepResult;
class Simulator;
}  // namespace hybridnav::world

namespace hybridnav::learning {

/// \brief Reward weights. The three presets are weight sets of one formula, per step:
/// r = success [goal] + collision [contact] + timeout [time limit] + progress (d_prev - d)
///     - slack - heading |bearing error in deg| + velocity v - turning |w|
///     - obstacle max(0, obstacle_range - min range)
/// where d is the distance to the goal along the remaining waypoints (m).
struct RewardConfig {
  double success = 10.0;
  double collision = -10.0;
  double timeout = 0.0;
  double progress = 2.0;        ///< per metre of progress
  double slack = 0.01;          ///< per step
  double heading = 0.0;         ///< per degree of bearing error to the waypoint
  double velocity = 0.0;        ///< per m/s of forward speed
  double turning = 0.0;         ///< per rad/s of yaw rate
  double obstacle = 0.0;        ///< per metre inside obstacle_range
  double obstacle_range = 1.0;  ///< (m)
  /// \brief `cimurs` (+100 goal, -100 collision, v/2 - |w|/2 - (1 - min range)/2 within 1 m;
  /// Cimurs et al. 2022), `shaping` (+5, -5, 1.2 x progress, -0.04 x heading error in deg) or
  /// `progress` (the defaults above). Throws InputError listing the names on another.
  static RewardConfig preset(const std::string& name);
  void validate() const;
};

/// \brief How goals are drawn each episode.
enum class GoalMode {
  RandomLocal,    ///< a random goal at a distance range from a random start, reachable by a
                  ///< path at most 1.5 x the straight line
  PathWaypoints,  ///< a far goal; the policy tracks the waypoints of a Theta* path to it
  Tasks,          ///< one of NavEnvConfig::tasks in the stage's single, fixed layout
};

/// \brief What the policy is steered to in the Tasks mode.
enum class LocalTarget {
  Path,  ///< the waypoints of a Theta* path on the known map: a local target on the global path
  Goal,  ///< the task's goal itself (end-to-end navigation)
};

/// \brief A fixed navigation task: a start situation and a target in one layout.
struct NavTask {
  std::string name;
  world::Pose2D start{};                    ///< (m, m, rad)
  world::Vec2 goal{};                       ///< (m)
  std::optional<world::Pose2D> hard_start;  ///< the hard-mode start (e.g. facing away)
};

/// \brief Obstacles the global planner never sees, added to the world per episode (tests of
/// how a policy copes with the unexpected): discs placed on the Theta* path of the episode,
/// away from start and goal, such that the task stays passable for the robot.
struct UnseenObstacles {
  int count = 0;             ///< discs per episode (0: none)
  double min_radius = 0.15;  ///< (m)
  double max_radius = 0.25;  ///< (m)
  double keep_clear = 1.5;   ///< no disc within this distance of start or goal (m)
  void validate() const;
};

/// \brief One stage of the curriculum: goal distances and the scenes to draw from.
struct CurriculumStage {
  double goal_min_distance = 1.0;          ///< (m)
  double goal_max_distance = 4.0;          ///< (m); PathWaypoints: the minimum start-goal distance
  std::vector<world::LoadedScene> scenes;  ///< generator scenes are re-drawn per pool entry
};

/// \brief Settings of NavEnv.
struct NavEnvConfig {
  NavSpec spec{};  ///< observation and action layout
  RewardConfig reward{};
  GoalMode goal_mode = GoalMode::RandomLocal;
  std::vector<CurriculumStage> stages;  ///< at least one
  double advance_success_rate = 0.8;    ///< running success that moves to the next stage
  int advance_window = 100;             ///< episodes of the running success rate
  int start_stage = 0;                  ///< stage of the first episode
  bool advance = true;                  ///< false holds the stage (evaluation)
  int scene_pool = 8;                   ///< generated layouts per generator scene
  int max_steps = 500;                  ///< episode length (truncation)
  double goal_tolerance = 0.3;          ///< (m)
  double start_clearance_margin = 0.1;  ///< start and goal keep radius + this free (m)
  /// \brief RandomLocal: the fraction of training episodes that track a path's waypoints
  /// instead (the hybrid's deployment); held-out evaluation keeps to local goals.
  double path_goal_fraction = 0.0;
  double waypoint_spacing = 1.0;        ///< PathWaypoints: handoff spacing (m)
  double waypoint_switch_radius = 0.6;  ///< PathWaypoints (m)
  // Tasks mode.
  std::vector<NavTask> tasks;  ///< the tasks (at least one with GoalMode::Tasks)
  int task = -1;               ///< >= 0: every episode runs this task; -1: uniform draw
  double start_jitter = 0.0;   ///< the start moves up to this far from the task's (m)
  double yaw_jitter = 0.0;     ///< and turns up to this much (rad)
  bool hard_starts = false;    ///< start from the tasks' hard_start where they have one
  LocalTarget local_target = LocalTarget::Path;
  UnseenObstacles unseen;                ///< obstacles the plan does not know
  double corruption_probability = 0.0;   ///< episodes with a damaged sensor
  std::vector<std::string> corruptions;  ///< specs drawn uniformly for those episodes
  /// \brief Dead beams reach the policy as the ranges of a ScanMemory of the episode's own
  /// earlier scans (what a robot without a map can know), instead of as 0.
  bool fill_dead_from_memory = false;
  /// \brief A SectorPredictor file: dead beams reach the policy as its prediction (from the
  /// live beams and the scan memory); empty: none. Excludes fill_dead_from_memory.
  std::filesystem::path predictor;
  std::uint64_t scene_seed = 1;  ///< seed of the generated layouts (eval: another)
  void validate() const;
};

/// \brief The navigation environment over world::Simulator, gym style.
///
/// reset(seed) draws a scene from the current stage's pool, a start and a goal, and whether
/// the sensor is damaged this episode; step(action) maps the tanh action to a twist, steps
/// the simulator (collisions end the episode) and returns the observation of the current
/// waypoint, the reward, terminated (goal or collision) and truncated (max_steps).
class NavEnv final : public Environment {
 public:
  explicit NavEnv(NavEnvConfig config);
  ~NavEnv() override;

  int observationDim() const override { return config_.spec.observationDim(); }
  int actionDim() const override { return 2; }
  Eigen::VectorXf reset(std::uint64_t seed) override;
  StepResult step(const Eigen::Ref<const Eigen::VectorXf>& action) override;

  int tasks() const override { return static_cast<int>(config_.tasks.size()); }
  std::string taskName(int task) const override;
  /// \brief Every following episode runs task `task` (-1: a uniform draw).
  void selectTask(int task) override;
  /// \brief The task of the current episode (-1 outside the Tasks mode).
  int currentTask() const { return current_task_; }

  /// \brief Collect (predictorInput, predictorTarget) of every step whose scan has a dead beam,
  /// to train a SectorPredictor by supervision (the clean scan is known here).
  void collectPredictorSamples(bool on);
  /// \brief The samples collected so far (columns), then forgets them.
  std::pair<Eigen::MatrixXf, Eigen::MatrixXf> takePredictorSamples();

  /// \brief The curriculum: stage and the outcomes of its recent episodes ("" = the start).
  std::string persistentState() const override;
  void restorePersistentState(const std::string& state) override;

  const NavEnvConfig& config() const { return config_; }
  int stage() const { return stage_; }
  /// \brief Whether the current episode's sensor is damaged.
  bool corrupted() const { return corrupted_; }
  const world::Pose2D& goal() const;
  const world::Pose2D& pose() const;
  /// \brief The waypoints of the current episode (the last is the goal).
  const std::vector<world::Pose2D>& waypoints() const { return waypoints_; }
  /// \brief The simulator of the current episode's layout.
  const world::Simulator& simulator() const;

 private:
  struct Pooled;
  /// What reset() drew: the layout, start, goal and the path whose waypoints the policy tracks.
  struct Draw {
    Pooled* pool = nullptr;
    world::Pose2D start{}, goal{};
    std::vector<world::Pose2D> path;
    double spacing = 1e9;
  };
  void buildPools();
  void checkTasks() const;
  std::optional<Draw> drawLocal(core::Rng& rng);
  std::optional<Draw> drawTask(core::Rng& rng);
  void placeUnseenObstacles(Draw& draw, core::Rng& rng);
  double remainingDistance() const;
  void recordOutcome(bool success);
  Eigen::VectorXf observe(const world::StepResult& st);

  NavEnvConfig config_;
  std::vector<std::vector<std::unique_ptr<Pooled>>> pools_;  // per stage
  int stage_ = 0;
  std::vector<std::uint8_t> recent_;  // outcomes of the last episodes in the stage
  Pooled* current_ = nullptr;
  ObservationBuilder builder_;
  planning::WaypointHandoff handoff_;  // the same rule as planning::Navigator
  std::vector<world::Pose2D> waypoints_;
  std::size_t waypoint_ = 0;
  Eigen::Vector2f last_action_ = Eigen::Vector2f::Zero();
  double last_distance_ = 0.0;
  int steps_ = 0;
  bool corrupted_ = false;
  int current_task_ = -1;
  std::optional<mapping::ScanMemory> memory_;  // memory or predictor fill, sample collection
  std::vector<float> filled_;
  std::unique_ptr<SectorPredictor> predictor_;
  bool collect_ = false;
  std::vector<Eigen::VectorXf> sample_inputs_, sample_targets_;
};

/// \brief Parses the `env:` block of a training config (type: navigation) into a config.
NavEnvConfig parseNavEnvConfig(const std::string& env_yaml, const std::filesystem::path& base_dir);

}  // namespace hybridnav::learning
