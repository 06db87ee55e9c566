// SafetyFilter: a forward check of the commanded arc and the nearest safe fallback.
#include "hybridnav/planning/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/diff_drive.hpp"

namespace hybridnav::planning {

using core::InputError;

void SafetyFilterConfig::validate() const {
  if (!(horizon > 0.0 && horizon <= 10.0))
    throw InputError("safety filter: horizon must be in (0, 10] s");
  if (!(margin >= 0.0 && margin <= 1.0))
    throw InputError("safety filter: margin must be in [0, 1] m");
  if (!(step > 0.0 && step <= horizon))
    throw InputError("safety filter: step must be in (0, horizon] s");
  if (!(track_horizon >= 0.0 && track_horizon <= 10.0))
    throw InputError("safety filter: track_horizon must be in [0, 10] s");
  if (v_samples < 2 || v_samples > 100 || w_samples < 1 || w_samples > 200)
    throw InputError("safety filter: v_samples must be in [2, 100] and w_samples in [1, 200]");
}

SafetyFilter::SafetyFilter(std::unique_ptr<LocalController> inner, world::RobotSpec robot,
                           SafetyFilterConfig config)
    : inner_(std::move(inner)), robot_(robot), config_(config) {
  if (!inner_) throw InputError("safety filter: no controller to filter");
  robot_.validate();
  config_.validate();
}

void SafetyFilter::reset() {
  inner_->reset();
  interventions_ = 0;
}

/// The end points of the live beams within `reach` of the robot, in the world frame.
std::vector<world::Vec2> SafetyFilter::obstacles(const Observation& o, double reach) const {
  std::vector<world::Vec2> points;
  for (std::size_t k = 0; k < o.scan.size(); ++k) {
    const double r = o.scan[k];
    if (!(r > 0.0) || r >= o.lidar.max_range || r > reach) continue;
    const double a = o.lidar.mount.theta + o.lidar.beamAngle(static_cast<int>(k));
    points.push_back(o.pose.transform(o.lidar.mount.transform({0.0, 0.0}) +
                                      world::Vec2{r * std::cos(a), r * std::sin(a)}));
  }
  return points;
}

namespace {

/// Whether the footprint at `pose`, grown by `m`, comes within `r` of the point `p`.
bool touches(const world::Footprint& f, const world::Pose2D& pose, world::Vec2 p, double r,
             double m) {
  if (f.kind == world::Footprint::Kind::Circle)
    return world::distance(p, pose.position()) < f.radius + m + r;
  // The box grown by the disc's radius: conservative by at most r (1 - 1/sqrt 2) at corners.
  const world::Vec2 local = pose.inverseTransform(p);
  return std::abs(local.x) < 0.5 * f.length + m + r && std::abs(local.y) < 0.5 * f.width + m + r;
}

}  // namespace

bool SafetyFilter::clear(const Observation& o, const world::Twist& command,
                         const std::vector<world::Vec2>& points) const {
  const world::DiffDrive drive(robot_.limits);
  const world::Footprint& f = robot_.footprint;
  const double m = config_.margin;
  const double stop = robot_.limits.a_max > 0.0 ? std::abs(command.v) / robot_.limits.a_max : 0.0;
  const double duration = std::max(config_.horizon, stop + config_.step);
  const double track_end = o.tracks.empty() ? 0.0 : config_.track_horizon;
  // A motion that takes longer than kMaxRolloutSteps to check (a robot that cannot brake in
  // time, or an absurd speed) is not proven safe: the bound holds whatever the scene says.
  if (!(std::max(duration, track_end) / config_.step <= kMaxRolloutSteps)) return false;
  world::Pose2D pose = o.pose;
  world::Twist twist = o.twist;
  for (double t = 0.0; t <= std::max(duration, track_end) + 1e-9; t += config_.step) {
    if (t <= duration + 1e-9)
      for (const world::Vec2& p : points)
        if (touches(f, pose, p, 0.0, m)) return false;
    if (t <= track_end + 1e-9)
      for (const mapping::Track& k : o.tracks)
        if (touches(f, pose, k.position + t * k.velocity, k.radius, m)) return false;
    if (t < duration)
      drive.step(pose, twist, t < config_.horizon ? command : world::Twist{0.0, 0.0}, config_.step);
  }
  return true;
}

bool SafetyFilter::safe(const Observation& o, const world::Twist& command) const {
  const double reach = std::abs(command.v) * (config_.horizon + 1.0) + std::abs(o.twist.v) +
                       robot_.footprint.boundingRadius() + config_.margin + 0.5;
  return clear(o, command, obstacles(o, reach));
}

world::Twist SafetyFilter::command(const Observation& o) {
  const world::Twist wanted = inner_->command(o);
  const world::DiffDriveLimits& lim = robot_.limits;
  const double reach = lim.v_max * (config_.horizon + 1.0) + robot_.footprint.boundingRadius() +
                       config_.margin + 0.5;
  const std::vector<world::Vec2> points = obstacles(o, reach);
  if (clear(o, wanted, points)) return wanted;
  ++interventions_;
  // The nearest safe command: speed closest to the wanted one first, then yaw rate.
  std::vector<double> ws{wanted.w};
  for (int j = 0; j < config_.w_samples; ++j)
    ws.push_back(
        config_.w_samples == 1 ? 0.0 : -lim.w_max + 2.0 * lim.w_max * j / (config_.w_samples - 1));
  const double v_top = std::clamp(wanted.v, lim.v_min, lim.v_max);
  double best = std::numeric_limits<double>::infinity();
  world::Twist chosen{0.0, 0.0};
  for (int i = 0; i < config_.v_samples; ++i) {
    const double v = v_top * (1.0 - double(i) / (config_.v_samples - 1));
    for (double w : ws) {
      const double cost = 10.0 * std::abs(v - wanted.v) / std::max(lim.v_max, 1e-9) +
                          std::abs(w - wanted.w) / std::max(lim.w_max, 1e-9);
      if (cost >= best) continue;
      if (clear(o, {v, w}, points)) {
        best = cost;
        chosen = {v, w};
      }
    }
  }
  return chosen;
}

}  // namespace hybridnav::planning
