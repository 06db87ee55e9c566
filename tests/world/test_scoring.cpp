#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/scoring.hpp"
#include "test_support.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

/// 10 x 4 m room at 0.05 m with border walls and optional one-cell walls across at x = 4 and
/// x = 7 (each leaving no gap).
Scene room(bool walls) {
  auto grid = hybridnav::test::walledGrid(200, 80, 0.05);
  if (walls) {
    hybridnav::test::wallAcross(*grid, 80);
    hybridnav::test::wallAcross(*grid, 140);
  }
  Scene s;
  s.grid = grid;
  s.robot.footprint.radius = 0.2;
  s.start = {1.0, 2.0, 0.0};
  s.goal = {9.0, 2.0, 0.0};
  s.goal_tolerance = 0.3;
  s.time_limit = 100.0;
  return s;
}

std::vector<TimedPose> straightLine(double x0, double x1, double y, double dt, double speed) {
  std::vector<TimedPose> out;
  const int n = static_cast<int>(std::round(std::abs(x1 - x0) / (speed * dt)));
  for (int k = 0; k <= n; ++k) out.push_back({k * dt, {x0 + (x1 - x0) * k / n, y, 0.0}});
  return out;
}

}  // namespace

TEST(NavigationScore, FormulaPoints) {
  const ScoreConfig c;
  EXPECT_DOUBLE_EQ(navigationScore(true, 0, 10.0, 10.0, c), 100.0);
  EXPECT_DOUBLE_EQ(navigationScore(true, 0, 11.0, 10.0, c), 100.0);  // up to 1.1 x: free
  EXPECT_NEAR(navigationScore(true, 0, 15.5, 10.0, c), 50.0, 1e-9);  // halfway to 2 x
  EXPECT_NEAR(navigationScore(true, 0, 20.0, 10.0, c), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(navigationScore(true, 0, 20.1, 10.0, c), 0.0);  // beyond d_max
  EXPECT_NEAR(navigationScore(true, 1, 10.0, 10.0, c), 90.0, 1e-9);
  EXPECT_NEAR(navigationScore(true, 3, 15.5, 10.0, c), 35.0, 1e-9);  // 0.7 x 0.5
  EXPECT_DOUBLE_EQ(navigationScore(true, 4, 10.0, 10.0, c), 0.0);    // c_max
  EXPECT_DOUBLE_EQ(navigationScore(false, 0, 10.0, 10.0, c), 0.0);
}

TEST(BarnScore, ClipsAtBothEnds) {
  // L = 10 m at 2 m/s: t_opt = 5 s.
  EXPECT_DOUBLE_EQ(barnScore(true, 8.0, 10.0, 2.0), 0.5);   // clipped up to 10 s
  EXPECT_DOUBLE_EQ(barnScore(true, 8.0, 10.0, 4.0), 0.25);  // clipped up to 20 s
  EXPECT_DOUBLE_EQ(barnScore(true, 30.0, 10.0, 2.0), 5.0 / 30.0);
  EXPECT_DOUBLE_EQ(barnScore(true, 100.0, 10.0, 2.0), 5.0 / 40.0);  // clipped down to 40 s
  EXPECT_DOUBLE_EQ(barnScore(false, 30.0, 10.0, 2.0), 0.0);
}

TEST(ScoreTrajectory, CleanRunInFreeSpace) {
  const Scene s = room(false);
  const auto traj = straightLine(1.0, 9.0, 2.0, 0.1, 0.5);
  const TrajectoryScore r = scoreTrajectory(s, traj, 8.0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_NEAR(r.distance, 8.0, 1e-9);
  EXPECT_NEAR(r.time, 16.0, 1e-9);
  EXPECT_TRUE(r.goal_reached);
  EXPECT_TRUE(r.success);
  EXPECT_NEAR(r.min_clearance, 9.95 - 9.0 - 0.2, 1e-6);  // at the goal, to the end wall
  EXPECT_NEAR(r.length_ratio, 1.0, 1e-9);
  EXPECT_NEAR(r.spl, 1.0, 1e-9);
  EXPECT_NEAR(r.navigation_score, 100.0, 1e-9);
  EXPECT_NEAR(r.barn_score_k2, 4.0 / 16.0, 1e-9);  // t_opt = 4 s, t = 16 s
  EXPECT_NEAR(r.mean_abs_angular_acceleration, 0.0, 1e-12);
  EXPECT_NEAR(r.mean_abs_jerk, 0.0, 1e-6);
}

TEST(ScoreTrajectory, CountsDistinctContactEventsAlongSweptSegments) {
  const Scene s = room(true);
  // 0.5 m samples: no sample lies inside either wall, yet both crossings are found, and the
  // several segments touching each wall count once.
  const auto traj = straightLine(1.0, 9.0, 2.0, 1.0, 0.5);
  const TrajectoryScore r = scoreTrajectory(s, traj, 8.0);
  EXPECT_EQ(r.collisions, 2);
  ASSERT_EQ(r.contacts.size(), 2u);
  EXPECT_NEAR(r.contacts[0].x, 4.0 - 0.2, 1e-3);
  EXPECT_NEAR(r.contacts[1].x, 7.0 - 0.2, 1e-3);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.goal_reached);
  EXPECT_NEAR(r.navigation_score, 80.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.barn_score_k2, 0.0);
}

TEST(ScoreTrajectory, DetourAndTimeout) {
  Scene s = room(false);
  s.time_limit = 20.0;
  // Out to x = 9 and back to x = 1: never ends at the goal, 16 m against an 8 m reference.
  auto traj = straightLine(1.0, 9.0, 2.0, 0.1, 0.5);
  const double t_end = traj.back().t;
  for (auto p : straightLine(9.0, 1.0, 2.0, 0.1, 0.5)) traj.push_back({t_end + p.t + 0.1, p.pose});
  const TrajectoryScore r = scoreTrajectory(s, traj, 8.0);
  EXPECT_FALSE(r.goal_reached);
  EXPECT_TRUE(r.timed_out);
  EXPECT_NEAR(r.distance, 16.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.navigation_score, 0.0);
}

TEST(ScoreTrajectory, RejectsBadTrajectories) {
  const Scene s = room(false);
  EXPECT_THROW(scoreTrajectory(s, std::vector<TimedPose>{}), core::InputError);
  std::vector<TimedPose> back{{1.0, {1, 2, 0}}, {0.5, {1.1, 2, 0}}};
  EXPECT_THROW(scoreTrajectory(s, back), core::InputError);
  std::vector<TimedPose> nan{{0.0, {std::nan(""), 2, 0}}};
  EXPECT_THROW(scoreTrajectory(s, nan), core::InputError);
}

TEST(TrajectoryCsv, RoundTripAndErrors) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto path = dir / "hybridnav_traj.csv";
  const auto traj = straightLine(1.0, 3.0, 2.0, 0.5, 1.0);
  saveTrajectoryCsv(path, traj);
  const auto back = loadTrajectoryCsv(path);
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t k = 0; k < traj.size(); ++k) {
    EXPECT_NEAR(back[k].t, traj[k].t, 1e-4);
    EXPECT_NEAR(back[k].pose.x, traj[k].pose.x, 1e-6);
  }
  core::writeFileAtomic(path, "time,x,y\n0,1,1\n1,2,2\n");  // no theta: heading from motion
  EXPECT_NEAR(loadTrajectoryCsv(path)[0].pose.theta, kPi / 4, 1e-12);
  core::writeFileAtomic(path, "t,x,y\n0,1,oops\n");
  try {
    loadTrajectoryCsv(path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  core::writeFileAtomic(path, "a,b\n1,2\n");
  EXPECT_THROW(loadTrajectoryCsv(path), core::InputError);
  std::filesystem::remove(path);
}
