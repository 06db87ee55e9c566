#include "hybridnav/learning/envs/observation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/nn/json.hpp"

namespace hybridnav::learning {
namespace {

using core::InputError;

}  // namespace

int NavSpec::observationDim() const {
  return scanChannels() * bins + 3 + (next_waypoint ? 3 : 0) + (last_action ? 2 : 0);
}

void NavSpec::validate() const {
  if (bins < 1) throw InputError("observation.bins must be >= 1, got " + std::to_string(bins));
  if (frames < 1 || frames > kMaxFrames)
    throw InputError("observation.frames must be in [1, " + std::to_string(kMaxFrames) +
                     "] (the limit), got " + std::to_string(frames));
  if (lidar_beams < bins)
    throw InputError("observation.bins (" + std::to_string(bins) + ") exceeds the LiDAR's " +
                     std::to_string(lidar_beams) + " beams");
  for (auto [v, f] : {std::pair{goal_scale, "observation.goal_scale"},
                      std::pair{lidar_max_range, "lidar.max_range"},
                      std::pair{range_scale, "observation.range_scale"},
                      std::pair{v_max, "action.v_max"}, std::pair{w_max, "action.w_max"},
                      std::pair{dt, "action.dt"}, std::pair{lidar_fov, "lidar.fov"}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string(f) + " must be positive, got " + std::to_string(v));
}

world::Twist NavSpec::toTwist(float a0, float a1) const {
  const double u = std::clamp<double>(a0, -1.0, 1.0), r = std::clamp<double>(a1, -1.0, 1.0);
  return {reverse ? u * v_max : 0.5 * (u + 1.0) * v_max, r * w_max};
}

std::string NavSpec::toJson() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"bins\":%d,\"frames\":%d,\"damaged\":\"%s\",\"next_waypoint\":%s,"
                "\"last_action\":%s,\"range_scale\":%.17g,\"goal_scale\":%.17g,\"lidar_beams\":%d,"
                "\"lidar_fov\":%.17g,"
                "\"lidar_max_range\":%.17g,\"v_max\":%.17g,\"w_max\":%.17g,\"reverse\":%s,"
                "\"dt\":%.17g,\"observation_dim\":%d,\"action_dim\":2}",
                bins, frames, damaged == DamagedBeams::Zero ? "zero" : "mask",
                next_waypoint ? "true" : "false", last_action ? "true" : "false", range_scale,
                goal_scale, lidar_beams, lidar_fov, lidar_max_range, v_max, w_max,
                reverse ? "true" : "false", dt, observationDim());
  return buf;
}

NavSpec NavSpec::fromJson(const std::string& json) {
  const nn::JsonValue root = nn::JsonValue::parse(json, "navigation spec");
  auto get = [&](const char* key) -> const nn::JsonValue& {
    const nn::JsonValue* v = root.find(key);
    if (!v) throw InputError(std::string("navigation spec: missing field '") + key + "'");
    return *v;
  };
  auto num = [&](const char* key) {
    try {
      return get(key).asDouble();
    } catch (const std::logic_error&) {
      throw InputError(std::string("navigation spec: field '") + key + "' is not a number");
    }
  };
  auto flag = [&](const char* key) {
    try {
      return get(key).asBool();
    } catch (const std::logic_error&) {
      throw InputError(std::string("navigation spec: field '") + key + "' is not a boolean");
    }
  };
  auto text = [&](const char* key) {
    try {
      return get(key).asString();
    } catch (const std::logic_error&) {
      throw InputError(std::string("navigation spec: field '") + key + "' is not a string");
    }
  };
  NavSpec s;
  s.bins = static_cast<int>(num("bins"));
  s.frames = static_cast<int>(num("frames"));
  const std::string d = text("damaged");
  if (d != "zero" && d != "mask")
    throw InputError("navigation spec: field 'damaged' must be zero or mask, got " +
                     core::quote(d));
  s.damaged = d == "zero" ? DamagedBeams::Zero : DamagedBeams::Mask;
  s.next_waypoint = flag("next_waypoint");
  s.last_action = flag("last_action");
  s.range_scale = num("range_scale");
  s.goal_scale = num("goal_scale");
  s.lidar_beams = static_cast<int>(num("lidar_beams"));
  s.lidar_fov = num("lidar_fov");
  s.lidar_max_range = num("lidar_max_range");
  s.v_max = num("v_max");
  s.w_max = num("w_max");
  s.reverse = flag("reverse");
  s.dt = num("dt");
  s.validate();
  return s;
}

void NavSpec::requireSensor(const world::LidarSpec& lidar) const {
  auto fail = [](const std::string& field, double policy, double sensor) {
    throw InputError("policy observation spec does not match the scene's LiDAR: " + field + " is " +
                     std::to_string(policy) + " for the policy but " + std::to_string(sensor) +
                     " for the scene");
  };
  if (lidar.beams != lidar_beams) fail("lidar.beams", lidar_beams, lidar.beams);
  if (std::abs(lidar.fov - lidar_fov) > 1e-6) fail("lidar.fov", lidar_fov, lidar.fov);
  if (std::abs(lidar.max_range - lidar_max_range) > 1e-6)
    fail("lidar.max_range", lidar_max_range, lidar.max_range);
}

ObservationBuilder::ObservationBuilder(NavSpec spec) : spec_(spec) {
  spec_.validate();
}

void ObservationBuilder::reset() {
  frames_.clear();
}

Eigen::VectorXf ObservationBuilder::bins(std::span<const float> scan) const {
  const int n = spec_.bins, beams = static_cast<int>(scan.size());
  const bool mask = spec_.damaged == DamagedBeams::Mask;
  Eigen::VectorXf out(mask ? 2 * n : n);
  const float inv = static_cast<float>(1.0 / spec_.range_scale);
  for (int b = 0; b < n; ++b) {
    const int k0 = b * beams / n, k1 = (b + 1) * beams / n;
    float lo = 1.0f;
    int live = 0;
    for (int k = k0; k < k1; ++k) {
      const float r = scan[static_cast<std::size_t>(k)];
      if (r > 0.0f) {
        ++live;
        lo = std::min(lo, r * inv);
      } else if (!mask) {
        lo = 0.0f;  // a dead beam passes through as 0
      }
    }
    out[b] = std::clamp(lo, 0.0f, 1.0f);
    if (mask) out[n + b] = k1 > k0 ? static_cast<float>(live) / static_cast<float>(k1 - k0) : 0.0f;
  }
  return out;
}

Eigen::VectorXf ObservationBuilder::build(std::span<const float> scan, const world::Pose2D& pose,
                                          const world::Pose2D& waypoint,
                                          const world::Pose2D& next_waypoint,
                                          const Eigen::Vector2f& last_action) {
  if (static_cast<int>(scan.size()) != spec_.lidar_beams)
    throw InputError("observation: scan has " + std::to_string(scan.size()) +
                     " beams, the policy expects " + std::to_string(spec_.lidar_beams));
  Eigen::VectorXf frame = bins(scan);
  if (frames_.empty())
    frames_.assign(static_cast<std::size_t>(spec_.frames), frame);
  else {
    frames_.pop_front();
    frames_.push_back(std::move(frame));
  }
  Eigen::VectorXf obs(spec_.observationDim());
  Eigen::Index at = 0;
  for (const auto& f : frames_) {
    obs.segment(at, f.size()) = f;
    at += f.size();
  }
  auto polar = [&](const world::Pose2D& target) {
    const world::Vec2 local = pose.inverseTransform(target.position());
    const double d = local.norm(), bearing = std::atan2(local.y, local.x);
    obs[at++] = static_cast<float>(d / spec_.goal_scale);
    obs[at++] = static_cast<float>(std::cos(bearing));
    obs[at++] = static_cast<float>(std::sin(bearing));
  };
  polar(waypoint);
  if (spec_.next_waypoint) polar(next_waypoint);
  if (spec_.last_action) {
    obs[at++] = last_action[0];
    obs[at++] = last_action[1];
  }
  return obs;
}

}  // namespace hybridnav::learning
