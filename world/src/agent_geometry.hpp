#pragma once

// Signed distance to the static shapes, shared by the agents' motion and their terrain.
#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world::agent_detail {

struct Feature {
  double signed_distance = std::numeric_limits<double>::infinity();  ///< negative inside (m)
  Vec2 normal{};  ///< outward unit normal at the nearest boundary point
};

inline Feature boxFeature(Vec2 p, Vec2 lo, Vec2 hi) {
  const Vec2 d{p.x - std::clamp(p.x, lo.x, hi.x), p.y - std::clamp(p.y, lo.y, hi.y)};
  const double n = d.norm();
  if (n > 0.0) return {n, (1.0 / n) * d};
  Feature f{p.x - lo.x, {-1.0, 0.0}};
  if (hi.x - p.x < f.signed_distance) f = {hi.x - p.x, {1.0, 0.0}};
  if (p.y - lo.y < f.signed_distance) f = {p.y - lo.y, {0.0, -1.0}};
  if (hi.y - p.y < f.signed_distance) f = {hi.y - p.y, {0.0, 1.0}};
  f.signed_distance = -f.signed_distance;
  return f;
}

inline Feature shapeFeature(Vec2 p, const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    const Vec2 d = p - c->center;
    const double n = d.norm();
    return {n - c->radius, n > 0.0 ? (1.0 / n) * d : Vec2{1.0, 0.0}};
  }
  const Box& b = std::get<Box>(shape);
  const double co = std::cos(b.yaw), si = std::sin(b.yaw);
  const Vec2 d = p - b.center;
  Feature f = boxFeature({co * d.x + si * d.y, -si * d.x + co * d.y},
                         {-b.half_extents.x, -b.half_extents.y}, b.half_extents);
  f.normal = {co * f.normal.x - si * f.normal.y, si * f.normal.x + co * f.normal.y};
  return f;
}

}  // namespace hybridnav::world::agent_detail
