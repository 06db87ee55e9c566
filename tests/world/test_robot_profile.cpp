#include <gtest/gtest.h>

#include <cmath>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/robot_profile.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

TEST(RobotProfile, TheJackalIsTheBarnKitsAndTheDiscTheOldDefault) {
  const RobotProfile& j = robotProfile("jackal");
  EXPECT_EQ(j.robot.footprint.kind, Footprint::Kind::Rectangle);
  EXPECT_DOUBLE_EQ(j.robot.footprint.length, 0.42);
  EXPECT_DOUBLE_EQ(j.robot.footprint.width, 0.33);
  // The circumscribed radius of the kit's footprint: hypot(0.21, 0.165).
  EXPECT_NEAR(j.robot.footprint.boundingRadius(), std::hypot(0.21, 0.165), 1e-12);
  EXPECT_DOUBLE_EQ(j.robot.limits.v_max, 2.0);
  EXPECT_DOUBLE_EQ(j.robot.limits.a_max, 10.0);
  EXPECT_EQ(j.lidar.beams, 720);
  // 270 degrees: the first and the last beam at -+135 degrees.
  EXPECT_NEAR(j.lidar.beamAngle(0), -2.35619449, 1e-8);
  EXPECT_NEAR(j.lidar.beamAngle(719), 2.35619449, 1e-8);
  j.robot.validate();
  j.lidar.validate();

  const RobotProfile& d = robotProfile("disc");
  EXPECT_DOUBLE_EQ(d.robot.footprint.radius, 0.25);
  EXPECT_EQ(d.lidar, LidarSpec{});
  EXPECT_EQ(robotProfileNames(), (std::vector<std::string>{"disc", "jackal"}));
  EXPECT_THROW(robotProfile("husky"), core::InputError);
}
