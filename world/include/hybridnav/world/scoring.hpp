#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {

/// \brief One sample of an executed trajectory.
struct TimedPose {
  double t = 0.0;  ///< time since the start (s)
  Pose2D pose{};
};

/// \brief Constants of the scores; all configurable, defaults as docs/cli.md ("Scores of an
/// executed trajectory") states.
struct ScoreConfig {
  double contact_tolerance = 0.01;  ///< clearance at or below this counts as contact (m)
  int max_collisions = 4;           ///< c_max: this many collisions or more scores 0
  double collision_penalty = 0.1;   ///< p_c: fraction lost per collision
  double free_ratio = 1.1;          ///< distance up to this x reference is not penalised
  double max_ratio = 2.0;           ///< d_max / reference: beyond it the score is 0
  double barn_speed = 2.0;          ///< v_ref of the BARN score (m/s)
  void validate() const;
};

/// \brief What FCL finds along an executed trajectory, and the metrics derived from it.
struct TrajectoryScore {
  int collisions = 0;                      ///< distinct contact events along the swept segments
  std::vector<Vec2> contacts;              ///< where each event began (m)
  double min_clearance = 0.0;              ///< over the samples (m); negative = penetration
  double mean_clearance = 0.0;             ///< over the samples (m)
  double distance = 0.0;                   ///< path length travelled (m)
  double time = 0.0;                       ///< duration (s)
  bool goal_reached = false;               ///< the last sample within the goal tolerance
  bool success = false;                    ///< goal reached without a collision
  bool timed_out = false;                  ///< not reached within the scene's time limit
  std::optional<double> reference_length;  ///< optimal length used (m)
  double length_ratio = 0.0;               ///< distance / reference (0 without a reference)
  /// \brief SPL's reference: the shortest collision-free path for the footprint when the caller
  /// gives one (compose::shortestPathLength), else the reference length (m).
  std::optional<double> spl_reference_length;
  double spl = 0.0;  ///< success weighted by path length (Anderson et al. 2018), splScore()
  double navigation_score = 0.0;               ///< percent, see navigationScore()
  double barn_score_k2 = 0.0;                  ///< BARN metric with lower clip 2 t_opt (max 0.5)
  double barn_score_k4 = 0.0;                  ///< BARN metric with lower clip 4 t_opt (max 0.25)
  double mean_abs_angular_acceleration = 0.0;  ///< rad/s^2
  double mean_abs_jerk = 0.0;                  ///< m/s^3
};

/// \brief Navigation score in percent: 0 when the goal is not reached, when collisions reach
/// c_max or when the distance exceeds max_ratio x reference; otherwise
/// 100 (1 - p_c collisions) f(d / reference) with f = 1 up to free_ratio, falling linearly
/// to 0 at max_ratio.
double navigationScore(bool goal_reached, int collisions, double distance, double reference,
                       const ScoreConfig& config = {});

/// \brief SPL of one run (Anderson et al. 2018): success * shortest / max(shortest, distance);
/// 0 without a positive shortest length.
double splScore(bool success, double distance, double shortest);

/// \brief BARN challenge metric: success * t_opt / clip(t, k t_opt, 8 t_opt),
/// t_opt = reference / v_ref (Perille et al. 2020; k = 4 until 2024-02, then 2).
double barnScore(bool success, double time, double reference, double k, double v_ref = 2.0);

/// \brief Scores an executed trajectory against the true scene with FCL.
///
/// Contacts are found on the swept segment between consecutive samples (so a fast robot is
/// not missed between samples) and counted as events: a run of contacting segments is one.
/// The reference length is `reference` if given, else the scene's (e.g. BARN's L); SPL uses
/// `spl_reference` when given, else the same reference. Without a reference the ratio-based
/// scores are 0 and the navigation score treats the distance as
/// unpenalised. `agents`, when given, holds the moving agents' states at each sample (as the
/// simulator recorded them); without it only the static world is checked.
/// Throws InputError on an empty trajectory, non-finite poses or times that go backwards.
TrajectoryScore scoreTrajectory(const Scene& scene, std::span<const TimedPose> trajectory,
                                std::optional<double> reference = std::nullopt,
                                const ScoreConfig& config = {},
                                std::span<const std::vector<AgentState>> agents = {},
                                std::optional<double> spl_reference = std::nullopt);

/// \brief Reads a trajectory CSV: a header naming columns `t`, `x`, `y` and optionally
/// `theta` (or `yaw`), then one sample per line. Throws InputError naming the file and line.
std::vector<TimedPose> loadTrajectoryCsv(const std::filesystem::path& path);
/// \brief loadTrajectoryCsv from the file's text; `source` names it in messages.
std::vector<TimedPose> parseTrajectoryCsv(std::string_view text, const std::string& source);
/// \brief Writes `t,x,y,theta[,v,w]` rows atomically.
void saveTrajectoryCsv(const std::filesystem::path& path, std::span<const TimedPose> trajectory,
                       std::span<const Twist> twists = {});

}  // namespace hybridnav::world
