#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/world/agent_system.hpp"
#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/corruption.hpp"
#include "hybridnav/world/diff_drive.hpp"
#include "hybridnav/world/lidar.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {

/// \brief What happens when the robot touches an obstacle.
enum class CollisionMode {
  EndEpisode,    ///< the episode ends at the first contact (training)
  StopAndCount,  ///< the robot is stopped at its last free pose, the contact counted (scoring)
};

/// \brief Simulator settings.
struct SimulatorConfig {
  double dt = 0.1;  ///< control period (s)
  CollisionMode collision_mode = CollisionMode::EndEpisode;
  std::string corruption;   ///< corruption spec ("" = clean sensor)
  bool end_at_goal = true;  ///< finish when within goal tolerance
  CollisionConfig collision{};
  AgentSystemConfig agents{};
  void validate() const;
};

/// \brief The state after reset() or one step().
struct StepResult {
  Pose2D pose{};
  Twist twist{};                  ///< twist actually applied over the last step (m/s, rad/s)
  std::vector<float> clean_scan;  ///< true ranges (m)
  std::vector<float> scan;        ///< ranges after corruption (m); 0 = damaged beam
  bool collided = false;          ///< a contact happened during the last step
  int collisions = 0;             ///< distinct contact events since reset
  bool reached_goal = false;
  bool timed_out = false;
  bool done = false;  ///< reached_goal, timed_out, or collided in EndEpisode mode
  double time = 0.0;  ///< simulated time since reset (s)
};

/// \brief The headless world: kinematics, moving agents, LiDAR with corruption, FCL contacts.
///
/// reset(seed) starts an episode (agents and sensor damage drawn from the seed); step(twist)
/// advances dt with the robot's limits, sweeps the motion for contact so a fast robot cannot
/// pass through a thin wall, then scans. Same seed and commands give the same trajectory.
class Simulator {
 public:
  explicit Simulator(Scene scene, SimulatorConfig config = {});

  /// \brief Starts an episode at the scene's start (or `start`), time 0, robot at rest.
  const StepResult& reset(std::uint64_t seed, std::optional<Pose2D> start = std::nullopt);
  /// \brief Applies `command` for dt; throws InputError on a non-finite command.
  const StepResult& step(const Twist& command);

  const Scene& scene() const { return scene_; }
  const SimulatorConfig& config() const { return config_; }
  const StepResult& state() const { return state_; }
  const std::vector<AgentState>& agents() const { return agents_.states(); }
  const Lidar& lidar() const { return lidar_; }
  const CollisionWorld& collisionWorld() const { return collision_; }
  const Corruption& corruption() const { return corruption_; }
  /// \brief Sets the goal of the running episode (goal sampling for training).
  void setGoal(const Pose2D& goal) { scene_.goal = goal; }
  /// \brief Replaces the sensor corruption; takes effect at the next reset().
  void setCorruption(Corruption corruption) { corruption_ = std::move(corruption); }

 private:
  void scan();

  Scene scene_;
  SimulatorConfig config_;
  DiffDrive drive_;
  Lidar lidar_;
  CollisionWorld collision_;
  AgentSystem agents_;
  Corruption corruption_;
  StepResult state_;
  std::vector<AgentState> agents_before_;
  bool in_contact_ = false;
};

}  // namespace hybridnav::world
