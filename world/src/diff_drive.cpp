#include "hybridnav/world/diff_drive.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::world {

Pose2D integrateUnicycle(const Pose2D& pose, const Twist& twist, double dt) {
  const double dtheta = twist.w * dt;
  Pose2D out = pose;
  if (std::abs(dtheta) < 1e-9) {
    // Second-order expansion of the arc keeps the result smooth as w -> 0.
    const double mid = pose.theta + 0.5 * dtheta;
    out.x += twist.v * dt * std::cos(mid);
    out.y += twist.v * dt * std::sin(mid);
  } else {
    const double r = twist.v / twist.w;
    out.x += r * (std::sin(pose.theta + dtheta) - std::sin(pose.theta));
    out.y -= r * (std::cos(pose.theta + dtheta) - std::cos(pose.theta));
  }
  out.theta = wrapAngle(pose.theta + dtheta);
  return out;
}

DiffDrive::DiffDrive(DiffDriveLimits limits) : limits_(limits) {
  limits_.validate();
}

Twist DiffDrive::limit(const Twist& current, const Twist& command, double dt) const {
  Twist target{std::clamp(command.v, limits_.v_min, limits_.v_max),
               std::clamp(command.w, -limits_.w_max, limits_.w_max)};
  auto approach = [dt](double from, double to, double rate) {
    if (rate <= 0.0) return to;
    const double step = rate * dt;
    return std::clamp(to, from - step, from + step);
  };
  return {approach(current.v, target.v, limits_.a_max),
          approach(current.w, target.w, limits_.alpha_max)};
}

Pose2D DiffDrive::step(Pose2D& pose, Twist& twist, const Twist& command, double dt) const {
  twist = limit(twist, command, dt);
  pose = integrateUnicycle(pose, twist, dt);
  return pose;
}

}  // namespace hybridnav::world
