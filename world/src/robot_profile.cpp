// The named robot profiles.
#include "hybridnav/world/robot_profile.hpp"

#include "hybridnav/core/error.hpp"

namespace hybridnav::world {
namespace {

RobotProfile disc() {
  RobotProfile p;
  p.name = "disc";
  p.robot.footprint = {Footprint::Kind::Circle, 0.25};
  p.robot.limits = DiffDriveLimits{};  // 0.5 m/s, 1 rad/s, 1 m/s^2, 2 rad/s^2
  p.lidar = LidarSpec{};               // 360 beams, 360 degrees, 0.1-10 m
  p.source =
      "hybridnav's BARN robot until now: a disc between the Jackal's inscribed (0.215 m) "
      "and circumscribed (0.333 m) radii";
  return p;
}

RobotProfile jackal() {
  RobotProfile p;
  p.name = "jackal";
  // the-barn-challenge, jackal_helper/configs/params/costmap_common_params.yaml:
  // footprint [[-0.21, -0.165], [-0.21, 0.165], [0.21, 0.165], [0.21, -0.165]].
  p.robot.footprint.kind = Footprint::Kind::Rectangle;
  p.robot.footprint.length = 0.42;
  p.robot.footprint.width = 0.33;
  // end_to_end/data/config.yaml (the kit's learning baseline): max_v 2, max_w 3.14;
  // jackal_helper/configs/params/base_local_planner_params.yaml: acc_lim_x 10.0,
  // acc_lim_theta 20.0. Forward only (the kit allows min_v -1; our policies do not reverse).
  p.robot.limits.v_min = 0.0;
  p.robot.limits.v_max = 2.0;
  p.robot.limits.w_max = 3.14;
  p.robot.limits.a_max = 10.0;
  p.robot.limits.alpha_max = 20.0;
  // jackal_description's front_laser (SICK LMS1xx in Gazebo), the kit's front/scan topic:
  // 720 samples from -2.35619 to 2.35619 rad, 0.1-30 m.
  p.lidar.beams = 720;
  p.lidar.fov = 4.71238898038469;
  p.lidar.min_range = 0.1;
  p.lidar.max_range = 30.0;
  p.source =
      "the BARN challenge kit (Daffan/the-barn-challenge): costmap_common_params.yaml, "
      "base_local_planner_params.yaml, end_to_end/data/config.yaml; front_laser of "
      "jackal_description";
  return p;
}

const std::vector<RobotProfile>& profiles() {
  static const std::vector<RobotProfile> all{disc(), jackal()};
  return all;
}

}  // namespace

const RobotProfile& robotProfile(const std::string& name) {
  for (const RobotProfile& p : profiles())
    if (p.name == name) return p;
  std::string list;
  for (const RobotProfile& p : profiles()) list += (list.empty() ? "" : ", ") + p.name;
  throw core::InputError("unknown robot profile " + core::quote(name) + " (valid: " + list + ")");
}

std::vector<std::string> robotProfileNames() {
  std::vector<std::string> names;
  for (const RobotProfile& p : profiles()) names.push_back(p.name);
  return names;
}

Scene withRobot(Scene scene, const RobotProfile& profile) {
  scene.robot = profile.robot;
  scene.lidar = profile.lidar;
  return scene;
}

}  // namespace hybridnav::world
