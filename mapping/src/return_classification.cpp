// Static / dynamic labelling of scan returns against a map, and clusters of the dynamic ones.
#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/tracking.hpp"

namespace hybridnav::mapping {
namespace {

constexpr double kOcclusionTolerance = 0.01;  // a neighbour this much nearer hides an end (m)
constexpr double kMaxSine = 0.99;  // a run wider than this encloses the sensor: no disc fit

void requirePositive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw core::InputError(field + " must be positive, got " + std::to_string(v));
}

void requireBeams(std::size_t n, const world::LidarSpec& spec, const char* what) {
  if (n != static_cast<std::size_t>(spec.beams))
    throw core::InputError(std::string(what) + ": " + std::to_string(n) + " values for a " +
                           std::to_string(spec.beams) + "-beam LiDAR");
}

/// A live return short of max_range by more than `margin` (m): a noisy sensor reads a little
/// under max_range where nothing is in range.
bool hasReturn(float r, const world::LidarSpec& spec, double margin = 1e-6) {
  return r > 0.0f && r < spec.max_range - margin;
}

DistanceMap distanceOf(const world::OccupancyGrid& map, const ClassifierConfig& config) {
  // Only "within the tolerance or not" matters; the cap keeps updates local.
  const double cap = std::max(1.0, config.static_tolerance + 4.0 * map.resolution());
  return DistanceMap(map, {.unknown_is_occupied = false, .max_distance = cap});
}

/// Points of one run of dynamic returns, as beam indices.
using Run = std::vector<int>;

Cluster summarize(const Run& run, world::Vec2 origin, const world::LidarSpec& spec,
                  std::span<const float> ranges, std::span<const world::Vec2> points) {
  Cluster c;
  c.first_beam = run.front();
  c.last_beam = run.back();
  c.points = static_cast<int>(run.size());
  double r_near = spec.max_range;
  for (const int k : run) {
    c.centroid = c.centroid + points[static_cast<std::size_t>(k)];
    r_near = std::min<double>(r_near, ranges[static_cast<std::size_t>(k)]);
  }
  c.centroid = (1.0 / c.points) * c.centroid;
  // The disc whose tangents from the sensor bound the run (see the header): half the angle
  // it subtends is alpha, sin(alpha) = R / (r_near + R).
  const int n = spec.beams;
  const int beams = (c.last_beam - c.first_beam + n) % n + 1;
  const double s =
      std::min(kMaxSine, std::sin(std::min(0.5 * beams * spec.angleIncrement(), 0.5 * world::kPi)));
  const double radius = r_near * s / (1.0 - s);
  c.radius = radius;
  c.spacing = r_near * spec.angleIncrement();
  const bool circle = spec.fov >= 2.0 * world::kPi - 1e-9;
  const auto hidden = [&](int beyond, int end) {
    if (!circle && (beyond < 0 || beyond >= n)) return true;  // the edge of the field of view
    const float r = ranges[static_cast<std::size_t>((beyond + n) % n)];
    return r == 0.0f || r < ranges[static_cast<std::size_t>(end)] - kOcclusionTolerance;
  };
  c.occluded = hidden(c.first_beam - 1, c.first_beam) || hidden(c.last_beam + 1, c.last_beam);
  const world::Vec2 toward = c.centroid - origin;
  const double d = toward.norm();
  c.center = d > 1e-9 ? origin + ((r_near + radius) / d) * toward : c.centroid;
  return c;
}

}  // namespace

void ClassifierConfig::validate() const {
  requirePositive(static_tolerance, "classifier.static_tolerance");
}

void ClusterConfig::validate() const {
  requirePositive(max_gap, "clustering.max_gap");
  requirePositive(max_radius, "clustering.max_radius");
  if (min_points < 1)
    throw core::InputError("clustering.min_points must be >= 1, got " + std::to_string(min_points));
}

ReturnClassifier::ReturnClassifier(const world::OccupancyGrid& map, ClassifierConfig config)
    : config_((config.validate(), config)),
      lo_(map.origin()),
      hi_(map.maxCorner()),
      distance_(distanceOf(map, config_)) {}

void ReturnClassifier::updateMap(const world::OccupancyGrid& map) {
  distance_.update(map);
}

void ReturnClassifier::updateMap(const world::OccupancyGrid& map, const CellBox& changed) {
  distance_.update(map, changed.i0, changed.j0, changed.i1, changed.j1);
}

ReturnClass ReturnClassifier::classifyPoint(world::Vec2 p) const {
  // Off the map, only the tolerance band around it can hold a point near a map obstacle
  // (a noisy return off the far face of a border wall).
  const double eps = 1e-9;
  const world::Vec2 q{std::clamp(p.x, lo_.x, hi_.x - eps), std::clamp(p.y, lo_.y, hi_.y - eps)};
  const double off = world::distance(p, q);
  if (!(off <= config_.static_tolerance)) return ReturnClass::Dynamic;
  return distance_.clearance(q) + off <= config_.static_tolerance ? ReturnClass::Static
                                                                  : ReturnClass::Dynamic;
}

void ReturnClassifier::classify(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                                std::span<const float> ranges, std::span<ReturnClass> out) const {
  requireBeams(ranges.size(), spec, "classify: ranges");
  requireBeams(out.size(), spec, "classify: classes");
  const world::Vec2 o = robot_pose.transform(spec.mount.position());
  const double heading = robot_pose.theta + spec.mount.theta;
  for (int k = 0; k < spec.beams; ++k) {
    const float r = ranges[static_cast<std::size_t>(k)];
    if (!hasReturn(r, spec, config_.static_tolerance)) {
      out[static_cast<std::size_t>(k)] = ReturnClass::None;
      continue;
    }
    const double a = heading + spec.beamAngle(k);
    out[static_cast<std::size_t>(k)] = classifyPoint(o + r * world::Vec2{std::cos(a), std::sin(a)});
  }
}

std::vector<Cluster> clusterReturns(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                                    std::span<const float> ranges,
                                    std::span<const ReturnClass> classes,
                                    const ClusterConfig& config) {
  config.validate();
  requireBeams(ranges.size(), spec, "clusterReturns: ranges");
  requireBeams(classes.size(), spec, "clusterReturns: classes");
  const world::Vec2 o = robot_pose.transform(spec.mount.position());
  const double heading = robot_pose.theta + spec.mount.theta;
  std::vector<world::Vec2> points(ranges.size());
  std::vector<Run> runs;
  for (int k = 0; k < spec.beams; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (classes[kk] != ReturnClass::Dynamic || !hasReturn(ranges[kk], spec)) continue;
    const double a = heading + spec.beamAngle(k);
    points[kk] = o + ranges[kk] * world::Vec2{std::cos(a), std::sin(a)};
    if (runs.empty() || world::distance(points[static_cast<std::size_t>(runs.back().back())],
                                        points[kk]) > config.max_gap)
      runs.emplace_back();
    runs.back().push_back(k);
  }
  // On a full circle the last run continues into the first across beam 0.
  const bool circle = spec.fov >= 2.0 * world::kPi - 1e-9;
  if (circle && runs.size() > 1 &&
      world::distance(points[static_cast<std::size_t>(runs.back().back())],
                      points[static_cast<std::size_t>(runs.front().front())]) <= config.max_gap) {
    runs.back().insert(runs.back().end(), runs.front().begin(), runs.front().end());
    runs.erase(runs.begin());
  }
  std::vector<Cluster> clusters;
  for (const Run& run : runs) {
    if (static_cast<int>(run.size()) < config.min_points) continue;
    const Cluster c = summarize(run, o, spec, ranges, points);
    if (c.radius <= config.max_radius) clusters.push_back(c);
  }
  return clusters;
}

}  // namespace hybridnav::mapping
