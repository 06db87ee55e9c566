#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "hybridnav/mapping/distance_map.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

// ---------------------------------------------------------------------------------------------
// Static vs dynamic returns

/// \brief What one beam's return is, judged against the robot's map.
enum class ReturnClass : std::uint8_t {
  None,     ///< no return: a dead beam (0), or max_range (within the static tolerance)
  Static,   ///< the end point lies on an obstacle of the map
  Dynamic,  ///< the end point lies in free, unknown or off-map space: something the map lacks
};

/// \brief Settings of a ReturnClassifier.
struct ClassifierConfig {
  /// \brief End points at most this far from an occupied map cell are static (m); one or two
  /// cells of the map, so that wall hits at any incidence count.
  double static_tolerance = 0.1;
  void validate() const;
};

/// \brief Labels the returns of a scan static (on the map's obstacles) or dynamic (anything
/// else) with one O(1) clearance lookup per beam in a DistanceMap of the map.
///
/// Unknown cells do not count as obstacles and end points outside the map are dynamic unless
/// they lie within the tolerance of an obstacle at its edge: only what the map positively
/// holds is static. The map is the known grid or the current belief;
/// updateMap() follows a belief as it grows.
class ReturnClassifier {
 public:
  explicit ReturnClassifier(const world::OccupancyGrid& map, ClassifierConfig config = {});
  /// \brief Re-reads `map` (same extent): recomputes only near the cells that changed.
  void updateMap(const world::OccupancyGrid& map);
  /// \brief As updateMap(map), when the caller knows only the cells of `changed` changed.
  void updateMap(const world::OccupancyGrid& map, const CellBox& changed);
  /// \brief Class of the return at world point p (m).
  ReturnClass classifyPoint(world::Vec2 p) const;
  /// \brief Classes of every beam of a scan taken from `robot_pose` (the spec's mount applied);
  /// out.size() and ranges.size() must equal spec.beams (InputError otherwise).
  void classify(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                std::span<const float> ranges, std::span<ReturnClass> out) const;
  const ClassifierConfig& config() const { return config_; }

 private:
  ClassifierConfig config_;
  world::Vec2 lo_{}, hi_{};  // the map's extent (m)
  DistanceMap distance_;
};

// ---------------------------------------------------------------------------------------------
// Clusters of dynamic returns

/// \brief Settings of clusterReturns.
struct ClusterConfig {
  double max_gap = 0.3;     ///< dynamic end points closer than this join one cluster (m)
  int min_points = 3;       ///< clusters with fewer returns are dropped (spikes, specks)
  double max_radius = 1.0;  ///< wider clusters are dropped: unmapped structure, not a mover (m)
  void validate() const;
};

/// \brief One object seen as a run of dynamic returns.
struct Cluster {
  world::Vec2 center{};    ///< estimated centre of the object (m, world frame)
  world::Vec2 centroid{};  ///< mean of the end points (m): biased toward the sensor
  double radius = 0.0;     ///< estimated radius of the object (m)
  int first_beam = 0;      ///< first beam of the run
  int last_beam = 0;       ///< last beam of the run (below first_beam when it wraps past beam 0)
  int points = 0;          ///< dynamic returns in it
  double spacing = 0.0;    ///< distance between neighbouring beams at its nearest range (m)
  /// \brief An end of the run is cut off, not a tangent: the beam beyond it is dead, outside
  /// the field of view or returns nearer (something in front). Radius and centre are then
  /// unreliable.
  bool occluded = false;
};

/// \brief Groups the dynamic returns of a scan into objects.
///
/// Dynamic end points are visited in beam order (around beam 0 on a full circle); one joins
/// the current cluster when it lies within max_gap of the previous one, whatever beams of
/// other classes lie between (dropout and static beams do not split a person).
///
/// A LiDAR sees only the near side of an object, so the mean of its end points lies short of
/// its centre (by about 0.8 R for a disc of radius R). Each cluster is read as a disc: its
/// run of beams ends at the two tangents from the sensor, so the run's angular width (its
/// beams from first to last, each standing for one beam spacing: the tangents lie half a
/// spacing beyond the outermost hits on average) is 2 alpha with sin(alpha) = R / D, and the
/// nearest range is r_near = D - R. That gives R = r_near sin(alpha) / (1 - sin(alpha)) in
/// closed form; the centre is placed at r_near + R along the bearing of the centroid. Exact
/// for a disc up to the beam spacing, and about R behind the nearest point for anything else.
std::vector<Cluster> clusterReturns(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                                    std::span<const float> ranges,
                                    std::span<const ReturnClass> classes,
                                    const ClusterConfig& config = {});

// ---------------------------------------------------------------------------------------------
// Tracks

/// \brief Settings of an ObstacleTracker. Times in s, as the scans' time stamps.
struct TrackerConfig {
  double acceleration_std = 1.5;      ///< white-acceleration process noise (m/s^2)
  double measurement_std = 0.05;      ///< noise of a cluster's centre (m) ...
  double spacing_noise = 0.3;         ///< ... plus this times its beam spacing (quantised tangents)
  double occluded_std = 0.3;          ///< noise of the centre of an occluded cluster, at least (m)
  double initial_velocity_std = 1.5;  ///< velocity uncertainty of a new track (m/s)
  double gate = 3.5;                  ///< a cluster beyond this Mahalanobis distance is no match
  int confirm_hits = 3;               ///< updates that confirm a track
  int max_misses = 5;             ///< consecutive misses (observable, unmatched) deleting a track
  double max_coast_time = 3.0;    ///< a track with no update for this long is deleted (s)
  double radius_smoothing = 0.3;  ///< weight of a new cluster's radius in the track's, (0, 1]
  void validate() const;
};

/// \brief A tracked object: constant-velocity state and covariance at `time`.
struct Track {
  std::uint64_t id = 0;                                  ///< unique within a tracker, increasing
  double time = 0.0;                                     ///< time of the state (s)
  world::Vec2 position{};                                ///< (m, world frame)
  world::Vec2 velocity{};                                ///< (m/s)
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  ///< of (x, y, vx, vy) (m, m/s)
  double radius = 0.0;                                   ///< smoothed radius of its clusters (m)
  int hits = 0;                                          ///< updates so far
  int misses = 0;                        ///< consecutive observable scans without a match
  double last_update = 0.0;              ///< time of the last update (s)
  bool confirmed = false;                ///< hits reached confirm_hits
  std::optional<std::size_t> detection;  ///< the cluster that updated it at the last update

  /// \brief Mean position at time t (m): position + (t - time) velocity.
  world::Vec2 positionAt(double t) const { return position + (t - time) * velocity; }
  double speed() const { return velocity.norm(); }
};

/// \brief Multi-object tracking of clusters with one constant-velocity Kalman filter per
/// track (state x, y, vx, vy; discrete white-noise acceleration model, Bar-Shalom, Li &
/// Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, 6.3.2).
///
/// Each update: every track is predicted to the scan time; track-cluster pairs within the
/// Mahalanobis gate of the predicted measurement are matched greedily, closest first (global
/// nearest neighbour without the Hungarian step); matched tracks get the Kalman update,
/// unmatched clusters start tentative tracks (zero velocity, initial_velocity_std). A track is
/// confirmed after confirm_hits updates. An unmatched track counts a miss only when the sensor
/// could have seen it (the caller's `observable`; a track in a dead sector or behind something
/// coasts); a tentative track goes at its first miss, a confirmed one after max_misses in a
/// row, and any track after max_coast_time without an update.
class ObstacleTracker {
 public:
  explicit ObstacleTracker(TrackerConfig config = {});
  /// \brief Forgets every track (ids keep counting).
  void reset();
  /// \brief One scan's clusters at `time` (s, not before the last update; InputError otherwise).
  void update(double time, std::span<const Cluster> clusters,
              const std::function<bool(const Track&)>& observable = {});
  /// \brief Every live track, tentative ones included, at the last update's time.
  std::span<const Track> tracks() const { return tracks_; }
  /// \brief The confirmed tracks at the last update's time.
  std::vector<Track> confirmed() const;
  /// \brief The confirmed tracks predicted to `time` (mean and covariance); the tracker is
  /// left unchanged.
  std::vector<Track> predict(double time) const;
  /// \brief Mahalanobis distance of a cluster's centre from the track's position.
  double mahalanobis(const Track& track, const Cluster& cluster) const;
  /// \brief The position noise of a cluster's centre (m): measurement_std and spacing_noise,
  /// or occluded_std for an occluded cluster.
  double measurementStd(const Cluster& cluster) const;
  const TrackerConfig& config() const { return config_; }

  /// \brief The Kalman prediction of one track over dt >= 0 (s).
  static void predictTrack(Track& track, double dt, double acceleration_std);
  /// \brief The Kalman update of one track with a measured position (m) of noise std (m).
  static void correctTrack(Track& track, world::Vec2 measurement, double measurement_std);

 private:
  /// The cluster matched to each track, if any.
  std::vector<std::optional<std::size_t>> associate(std::span<const Cluster> clusters) const;
  Track startTrack(double time, const Cluster& cluster, std::size_t index);

  TrackerConfig config_;
  std::vector<Track> tracks_;
  std::uint64_t next_id_ = 1;
  std::optional<double> time_;
};

// ---------------------------------------------------------------------------------------------
// The perception step of one robot

/// \brief Settings of Perception.
struct PerceptionConfig {
  ClassifierConfig classifier{};
  ClusterConfig clustering{};
  TrackerConfig tracker{};
  /// \brief A confirmed track at least this fast is moving (m/s): its returns, like those of
  /// tentative tracks, are kept out of a map built from the scans (maskMovingReturns).
  double moving_speed = 0.3;
  void validate() const;
};

/// \brief Classify, cluster and track for one robot: each scan's returns are labelled against
/// the robot's map (the known grid or its belief), the dynamic ones clustered, and the
/// clusters tracked.
///
/// A track counts a miss only when the beam toward its predicted centre is live, within
/// range and not blocked by a nearer return: people in a dead sector or behind another person
/// coast at their last velocity until max_coast_time.
class Perception {
 public:
  explicit Perception(const world::OccupancyGrid& map, PerceptionConfig config = {});
  /// \brief Follows a changed map (same extent), e.g. the belief after a scan was integrated.
  void updateMap(const world::OccupancyGrid& map) { classifier_.updateMap(map); }
  void updateMap(const world::OccupancyGrid& map, const CellBox& changed) {
    classifier_.updateMap(map, changed);
  }
  /// \brief Forgets every track.
  void reset();
  /// \brief One scan (ranges in m, 0 = dead beam) taken at `time` (s) from `robot_pose`.
  void update(double time, const world::Pose2D& robot_pose, const world::LidarSpec& spec,
              std::span<const float> ranges);

  /// \brief The class of every beam of the last scan.
  std::span<const ReturnClass> classes() const { return classes_; }
  /// \brief The clusters of the last scan.
  std::span<const Cluster> clusters() const { return clusters_; }
  /// \brief The confirmed tracks at the last scan's time (valid until the next update).
  std::span<const Track> tracks() const { return confirmed_; }
  const ObstacleTracker& tracker() const { return tracker_; }
  const PerceptionConfig& config() const { return config_; }
  /// \brief Sets to 0 the dynamic returns of the last scan's clusters that updated or started
  /// a track not known to stand still (tentative, or confirmed and at least moving_speed
  /// fast), so that a map built from `ranges` (the last scan) leaves people out while what
  /// stands still joins it a few scans late. Returns how many beams it zeroed.
  std::size_t maskMovingReturns(std::span<float> ranges) const;

 private:
  bool observable(const Track& track, std::span<const float> ranges) const;

  PerceptionConfig config_;
  ReturnClassifier classifier_;
  ObstacleTracker tracker_;
  std::vector<ReturnClass> classes_;
  std::vector<Cluster> clusters_;
  std::vector<Track> confirmed_;
  world::LidarSpec spec_{};
  world::Pose2D sensor_{};  // the sensor's pose at the last scan
};

}  // namespace hybridnav::mapping
