// validate() of the world's plain config structs: one place for their range checks.
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/collision.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/robot.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {
namespace {

void requirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw core::InputError(std::string(field) + " must be positive and finite, got " +
                           std::to_string(value));
}

void requireAtMost(double value, double limit, const char* field, const char* unit) {
  if (value > limit)
    throw core::InputError(std::string(field) + " must be at most " + std::to_string(limit) + unit +
                           " (the limit), got " + std::to_string(value));
}

void requireFinite(double value, const char* field) {
  if (!std::isfinite(value))
    throw core::InputError(std::string(field) + " must be finite, got " + std::to_string(value));
}

}  // namespace

double Footprint::boundingRadius() const {
  return kind == Kind::Circle ? radius : 0.5 * std::hypot(length, width);
}

void Footprint::validate() const {
  if (kind == Kind::Circle) {
    requirePositive(radius, "robot.radius");
    requireAtMost(radius, kMaxRobotRadius, "robot.radius", " m");
  } else {
    requirePositive(length, "robot.length");
    requirePositive(width, "robot.width");
    requireAtMost(boundingRadius(), kMaxRobotRadius, "robot bounding radius (length, width)", " m");
  }
}

void DiffDriveLimits::validate() const {
  requirePositive(v_max, "robot.v_max");
  requirePositive(w_max, "robot.w_max");
  requireFinite(v_min, "robot.v_min");
  requireFinite(a_max, "robot.a_max");
  requireFinite(alpha_max, "robot.alpha_max");
  if (v_min > v_max)
    throw core::InputError("robot.v_min (" + std::to_string(v_min) + ") exceeds robot.v_max (" +
                           std::to_string(v_max) + ")");
}

void LidarSpec::validate() const {
  if (beams < 1) throw core::InputError("lidar.beams must be >= 1, got " + std::to_string(beams));
  if (beams > kMaxLidarBeams)
    throw core::InputError("lidar.beams must be at most " + std::to_string(kMaxLidarBeams) +
                           " (the limit), got " + std::to_string(beams));
  requirePositive(fov, "lidar.fov");
  if (fov > 2.0 * kPi + 1e-9)
    throw core::InputError("lidar.fov must be at most 2 pi rad (360 deg), got " +
                           std::to_string(fov));
  requirePositive(max_range, "lidar.max_range");
  requireFinite(min_range, "lidar.min_range");
  if (min_range < 0.0 || min_range >= max_range)
    throw core::InputError("lidar.min_range must be in [0, max_range), got " +
                           std::to_string(min_range));
  if (!isFinite(mount)) throw core::InputError("lidar.mount must be finite");
}

void CollisionConfig::validate() const {
  requirePositive(wall_height, "collision.wall_height");
  requirePositive(sweep_tolerance, "collision.sweep_tolerance");
}

void Scene::validate() const {
  if (!grid) throw core::InputError("scene " + core::quote(name) + " has no map");
  robot.validate();
  lidar.validate();
  if (!isFinite(start))
    throw core::InputError("scene " + core::quote(name) + ": start must be finite");
  if (!isFinite(goal))
    throw core::InputError("scene " + core::quote(name) + ": goal must be finite");
  requirePositive(goal_tolerance, "goal_tolerance");
  requirePositive(time_limit, "time_limit");
  requireAtMost(time_limit, kMaxSceneTimeLimit, "time_limit", " s");
  if (agents.size() > static_cast<std::size_t>(kMaxAgents))
    throw core::InputError("scene " + core::quote(name) + " has " + std::to_string(agents.size()) +
                           " agents, more than the limit of " + std::to_string(kMaxAgents));
  if (reference_length) requirePositive(*reference_length, "reference_length");
}

}  // namespace hybridnav::world
