#include <gtest/gtest.h>

#include <cmath>

#include "hybridnav/planning/waypoint_handoff.hpp"

using namespace hybridnav;
using planning::WaypointHandoff;
using world::Pose2D;

TEST(WaypointHandoff, ResamplesAtSpacingAndKeepsGoal) {
  // An L: 4.5 m east then 3 m north, spacing 1 m.
  WaypointHandoff h({{0, 0, 0}, {4.5, 0, 0}, {4.5, 3, 1.0}},
                    {.spacing = 1.0, .switch_radius = 0.3});
  const auto& w = h.waypoints();
  ASSERT_EQ(w.size(), 9u);  // 0, 1, ..., 7 m and the goal at 7.5 m
  for (std::size_t k = 1; k + 1 < w.size(); ++k) {
    EXPECT_NEAR(std::hypot(w[k].x - w[k - 1].x, w[k].y - w[k - 1].y),
                k == 5 ? std::hypot(0.5, 0.5) : 1.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(w.back().x, 4.5);
  EXPECT_DOUBLE_EQ(w.back().y, 3.0);
  EXPECT_DOUBLE_EQ(w.back().theta, 1.0);
  EXPECT_NEAR(w[5].theta, std::atan2(1, 0), 1e-12);  // on the northward leg
  EXPECT_DOUBLE_EQ(h.pathLength(), 7.5);
}

TEST(WaypointHandoff, AdvancesWithTheRobotAndNeverGoesBack) {
  WaypointHandoff h({{0, 0, 0}, {10, 0, 0}}, {.spacing = 1.0, .switch_radius = 0.5});
  EXPECT_EQ(h.currentIndex(), 1u);
  EXPECT_EQ(h.update({0.2, 0.1, 0}), 1u);
  EXPECT_EQ(h.update({0.6, 0.0, 0}), 2u);    // within 0.5 of waypoint 1
  EXPECT_EQ(h.update({3.4, -0.3, 0}), 4u);   // passed 2 and 3: skipped
  EXPECT_EQ(h.update({1.0, 0.0, 0}), 4u);    // robot drove back: index holds
  EXPECT_EQ(h.update({20.0, 0.0, 0}), 10u);  // far past the end: the last is kept
  EXPECT_TRUE(h.atLast());
}

TEST(WaypointHandoff, ProjectionDoesNotJumpAcrossAHairpin) {
  // Out 5 m along y = 0 and back along y = 1: standing at the start of the path, the robot
  // is close to the return leg's end, but must track the outbound leg.
  WaypointHandoff h({{0, 0, 0}, {5, 0, 0}, {5, 1, 0}, {0, 1, 0}},
                    {.spacing = 0.5, .switch_radius = 0.2});
  h.update({0.1, 0.3, 0});
  EXPECT_LT(h.current().x, 1.0);
  EXPECT_NEAR(h.current().y, 0.0, 1e-12);
}

TEST(WaypointHandoff, DistanceToPath) {
  WaypointHandoff h({{0, 0, 0}, {4, 0, 0}, {4, 4, 0}});
  EXPECT_NEAR(h.distanceToPath({2, 1}), 1.0, 1e-12);
  EXPECT_NEAR(h.distanceToPath({5, 2}), 1.0, 1e-12);
  EXPECT_NEAR(h.distanceToPath({-3, -4}), 5.0, 1e-12);
}
