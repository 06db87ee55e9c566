#include "hybridnav/world/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::world {
namespace {

constexpr double kContactBackoff = 1e-3;  // m

}  // namespace
void SimulatorConfig::validate() const {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw core::InputError("simulator.dt must be positive and finite, got " + std::to_string(dt));
  collision.validate();
  agents.validate();
}

Simulator::Simulator(Scene scene, SimulatorConfig config)
    : scene_((scene.validate(), std::move(scene))),
      config_((config.validate(), std::move(config))),
      drive_(scene_.robot.limits),
      lidar_(scene_.lidar, scene_.grid, scene_.shapes),
      collision_(*scene_.grid, scene_.shapes, scene_.robot.footprint, config_.collision),
      agents_(scene_.agents, scene_.grid, scene_.shapes, config_.agents),
      corruption_(Corruption::parse(config_.corruption)) {}

const StepResult& Simulator::reset(std::uint64_t seed, std::optional<Pose2D> start) {
  core::Rng rng(seed);
  agents_.reset(rng.fork());
  corruption_.reset(rng.fork());
  state_ = StepResult{};
  state_.pose = start.value_or(scene_.start);
  if (!isFinite(state_.pose)) throw core::InputError("simulator reset: start pose is not finite");
  in_contact_ = collision_.collides(state_.pose, agents_.states());
  scan();
  return state_;
}

const StepResult& Simulator::step(const Twist& command) {
  if (!isFinite(command))
    throw core::InputError("simulator step: command is not finite (v = " +
                           std::to_string(command.v) + ", w = " + std::to_string(command.w) + ")");
  const double dt = config_.dt;
  const Pose2D before = state_.pose;
  const Twist twist = drive_.limit(state_.twist, command, dt);
  Pose2D after = integrateUnicycle(before, twist, dt);
  // Agents move over the step from where they were; the robot is an obstacle to them.
  agents_before_ = agents_.states();
  const AgentState robot_disc{before.position(), {}, scene_.robot.footprint.boundingRadius()};
  agents_.step(dt, std::span<const AgentState>(&robot_disc, 1));
  state_.time += dt;

  // The exact arc is swept, so a fast robot cannot pass through a thin wall between steps.
  const std::optional<double> contact = collision_.sweepArc(before, twist, dt, agents_before_);
  state_.collided = contact.has_value();
  state_.twist = twist;
  if (state_.collided) {
    if (!in_contact_) ++state_.collisions;
    if (config_.collision_mode == CollisionMode::StopAndCount) {
      // Stop just short of the contact (1 mm back along the motion), so the next step starts
      // free and can turn or back away.
      const Footprint& fp = scene_.robot.footprint;
      const double rotation_arm = fp.kind == Footprint::Kind::Circle ? 0.0 : fp.boundingRadius();
      const double travel = (std::abs(twist.v) + rotation_arm * std::abs(twist.w)) * dt;
      const double back = travel > 0.0 ? kContactBackoff / travel : 1.0;
      after = integrateUnicycle(before, twist, std::max(0.0, *contact - back) * dt);
      state_.twist = {};
    }
  }
  in_contact_ = state_.collided;
  state_.pose = after;
  state_.reached_goal =
      distance(state_.pose.position(), scene_.goal.position()) <= scene_.goal_tolerance;
  state_.timed_out = state_.time >= scene_.time_limit - 1e-9;
  state_.done = (config_.end_at_goal && state_.reached_goal) || state_.timed_out ||
                (state_.collided && config_.collision_mode == CollisionMode::EndEpisode);
  scan();
  return state_;
}

void Simulator::scan() {
  state_.clean_scan.resize(static_cast<std::size_t>(scene_.lidar.beams));
  lidar_.scan(state_.pose, agents_.states(), state_.clean_scan);
  state_.scan = state_.clean_scan;
  corruption_.apply(state_.scan, scene_.lidar);
}

}  // namespace hybridnav::world
