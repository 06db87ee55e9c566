#pragma once

#include <cmath>
#include <numbers>

namespace hybridnav::world {

inline constexpr double kPi = std::numbers::pi;

/// \brief Wraps an angle to (-pi, pi] (radians).
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// \brief A point or vector in the world frame (metres).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2 a, Vec2 b) = default;
  double dot(Vec2 o) const { return x * o.x + y * o.y; }
  double cross(Vec2 o) const { return x * o.y - y * o.x; }
  double norm() const { return std::hypot(x, y); }
  double squaredNorm() const { return x * x + y * y; }
};

inline double distance(Vec2 a, Vec2 b) {
  return (a - b).norm();
}

/// \brief A planar pose: position (m) and heading theta (rad, wrapped to (-pi, pi]).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }
  /// \brief Maps a point from this pose's frame to the world frame.
  Vec2 transform(Vec2 local) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * local.x - s * local.y, y + s * local.x + c * local.y};
  }
  /// \brief Maps a world point into this pose's frame.
  Vec2 inverseTransform(Vec2 world) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = world.x - x, dy = world.y - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  friend bool operator==(const Pose2D&, const Pose2D&) = default;
};

/// \brief A unicycle velocity command: forward speed v (m/s) and yaw rate w (rad/s).
struct Twist {
  double v = 0.0;
  double w = 0.0;
  friend bool operator==(const Twist&, const Twist&) = default;
};

/// \brief True when every field is finite (no NaN or infinity).
inline bool isFinite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}
inline bool isFinite(const Twist& t) {
  return std::isfinite(t.v) && std::isfinite(t.w);
}

}  // namespace hybridnav::world
