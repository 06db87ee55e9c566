#pragma once

#include <string>
#include <vector>

#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/robot.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::world {

/// \brief A named robot: footprint, limits and LiDAR, chosen with `--robot NAME` and the
/// `env.robot` key of training configs.
struct RobotProfile {
  std::string name;
  RobotSpec robot;
  LidarSpec lidar;
  std::string source;  ///< where the numbers come from
};

/// \brief The profiles: "disc" (the 0.25 m disc at 0.5 m/s with a 360-beam, 360 degree, 10 m
/// LiDAR that BARN scenes used so far) and "jackal" (the Clearpath Jackal of the BARN challenge
/// kit: its 0.42 x 0.33 m footprint, 2 m/s, 3.14 rad/s, 10 m/s^2 and 20 rad/s^2, and the
/// front laser's 720 beams over 270 degrees, 0.1-30 m). InputError listing them on another name.
const RobotProfile& robotProfile(const std::string& name);
std::vector<std::string> robotProfileNames();

/// \brief The scene with the profile's robot and LiDAR.
Scene withRobot(Scene scene, const RobotProfile& profile);

}  // namespace hybridnav::world
