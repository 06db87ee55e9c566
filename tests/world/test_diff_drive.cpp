#include <gtest/gtest.h>

#include <cmath>

#include "hybridnav/world/diff_drive.hpp"

using namespace hybridnav::world;

TEST(Unicycle, StraightLineAlongHeading) {
  const Pose2D p = integrateUnicycle({1.0, 2.0, kPi / 4}, {0.5, 0.0}, 2.0);
  EXPECT_NEAR(p.x, 1.0 + std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(p.theta, kPi / 4, 1e-12);
}

TEST(Unicycle, QuarterCircleMatchesClosedFormArc) {
  // v = 1, w = 1: a circle of radius 1 about (0, 1); after pi/2 s the robot is at (1, 1).
  const Pose2D p = integrateUnicycle({0.0, 0.0, 0.0}, {1.0, 1.0}, kPi / 2);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, kPi / 2, 1e-12);
}

TEST(Unicycle, ManySmallStepsEqualOneLargeStep) {
  Pose2D a{0.3, -0.2, 2.5};
  const Twist t{0.4, -0.7};
  for (int k = 0; k < 1000; ++k) a = integrateUnicycle(a, t, 0.01);
  const Pose2D b = integrateUnicycle({0.3, -0.2, 2.5}, t, 10.0);
  EXPECT_NEAR(a.x, b.x, 1e-9);
  EXPECT_NEAR(a.y, b.y, 1e-9);
  EXPECT_NEAR(wrapAngle(a.theta - b.theta), 0.0, 1e-9);
}

TEST(Unicycle, TinyYawRateIsContinuousWithStraightLine) {
  const Pose2D a = integrateUnicycle({0, 0, 0.1}, {1.0, 1e-11}, 1.0);
  const Pose2D b = integrateUnicycle({0, 0, 0.1}, {1.0, 2e-9}, 1.0);
  EXPECT_NEAR(a.x, b.x, 1e-8);
  EXPECT_NEAR(a.y, b.y, 1e-8);
}

TEST(Unicycle, FullTurnInPlaceWrapsHeading) {
  const Pose2D p = integrateUnicycle({0, 0, 3.0}, {0.0, 1.0}, 1.0);
  EXPECT_NEAR(p.theta, 4.0 - 2 * kPi, 1e-12);
  EXPECT_GT(p.theta, -kPi);
  EXPECT_LE(p.theta, kPi);
}

TEST(DiffDrive, ClampsCommandToVelocityLimits) {
  DiffDrive drive({.v_min = 0.0, .v_max = 0.5, .w_max = 1.0, .a_max = 0.0, .alpha_max = 0.0});
  const Twist t = drive.limit({}, {2.0, -3.0}, 0.1);
  EXPECT_DOUBLE_EQ(t.v, 0.5);
  EXPECT_DOUBLE_EQ(t.w, -1.0);
  EXPECT_DOUBLE_EQ(drive.limit({}, {-1.0, 0.0}, 0.1).v, 0.0);
}

TEST(DiffDrive, AccelerationLimitRampsSpeed) {
  DiffDrive drive({.v_min = -0.5, .v_max = 0.5, .w_max = 1.0, .a_max = 1.0, .alpha_max = 2.0});
  Pose2D pose{};
  Twist twist{};
  drive.step(pose, twist, {0.5, 1.0}, 0.1);
  EXPECT_NEAR(twist.v, 0.1, 1e-12);
  EXPECT_NEAR(twist.w, 0.2, 1e-12);
  for (int k = 0; k < 10; ++k) drive.step(pose, twist, {0.5, 1.0}, 0.1);
  EXPECT_NEAR(twist.v, 0.5, 1e-12);
  EXPECT_NEAR(twist.w, 1.0, 1e-12);
}

TEST(DiffDrive, RejectsInvalidLimits) {
  EXPECT_THROW(DiffDrive({.v_min = 0.0, .v_max = -1.0}), std::runtime_error);
  EXPECT_THROW(DiffDrive({.v_min = 1.0, .v_max = 0.5}), std::runtime_error);
}

TEST(WrapAngle, IntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2 * kPi, 1e-12);
}
